# Every person the SPENCER tracker follows at one instant (SPENCER's definition).
Header header
TrackedPerson[] tracks
