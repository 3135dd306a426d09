// The publish thread's triple buffer under ThreadSanitizer (ros.PublishThreadTsan;
// built with -fsanitize=thread, docs/ros.md "The 1 kHz path"): the control
// thread commits 200,000 messages as fast as it can while the publish thread
// takes them, as controller_outputs.cpp uses LatestMessage and PublishThread.
// Fails on a data race (TSan's report, exit 66), a torn message (its fields
// from two commits), messages out of order, a last message not delivered, or
// published + overwritten != committed. No ROS: the header has none.
#include <cstdio>
#include <vector>

#include "publish_thread.hpp"

namespace {

struct Message {
  long seq = -1;
  std::vector<double> payload;  // sized once: copying into it never allocates
  long check = -1;
};

}  // namespace

int main() {
  using omniwbc::ros_adapter::LatestMessage;
  using omniwbc::ros_adapter::PublishThread;
  constexpr long kMessages = 200000;
  Message prototype;
  prototype.payload.assign(64, 0.0);
  long received = 0, last = -1, torn = 0, disorder = 0;
  PublishThread thread;
  LatestMessage<Message>& slot = thread.add<Message>(prototype, [&](const Message& m) {
    // The publish thread: the message is whole and newer than the last one.
    bool whole = m.check == m.seq;
    for (double v : m.payload) whole = whole && v == static_cast<double>(m.seq);
    torn += !whole;
    disorder += m.seq <= last;
    last = m.seq;
    ++received;
  });
  thread.start();
  for (long k = 0; k < kMessages; ++k) {  // the control thread
    Message& m = slot.back();
    m.seq = k;
    for (double& v : m.payload) v = static_cast<double>(k);
    m.check = k;
    slot.commit();
    thread.notify();
  }
  thread.stop();  // publishes what is left, then joins
  const unsigned long overwritten = slot.overwritten();
  std::printf("measured: %ld messages committed, %ld published, %lu overwritten; last %ld, torn %ld, out of order %ld\n",
              kMessages, received, overwritten, last, torn, disorder);
  const bool ok = torn == 0 && disorder == 0 && last == kMessages - 1 &&
                  static_cast<unsigned long>(received) + overwritten == static_cast<unsigned long>(kMessages);
  if (!ok) std::printf("FAILED\n");
  return ok ? 0 : 1;
}
