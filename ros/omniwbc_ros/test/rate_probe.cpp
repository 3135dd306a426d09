// omniwbc_rate_probe (a test node of ros.sim_rate, test_rate.py): what hztest
// measures, in C++ so that the measuring does not starve the nodes measured (a
// Python subscriber of a 1 kHz topic takes 70 % of a core here). It subscribes
// to ~topic (std_msgs/Float64MultiArray, the controller's arm effort command),
// counts the messages as they arrive (steady clock) and publishes, every
// ~report_period, ~count (std_msgs/Float64MultiArray): [seconds since the
// first message, messages received since, the largest gap between two since
// the previous report, s].
#include <algorithm>
#include <chrono>
#include <mutex>
#include <string>

#include <ros/ros.h>
#include <std_msgs/Float64MultiArray.h>

namespace {

using Clock = std::chrono::steady_clock;

struct Count {
  std::mutex mutex;
  bool started = false;
  Clock::time_point first, last;
  double messages = 0, max_gap = 0;  // since the first message; s
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "omniwbc_rate_probe");
  ros::NodeHandle pnh("~");
  std::string topic = "/omniwbc_controller/arm_effort_command";
  double report_period = 0.5;
  pnh.param("topic", topic, topic);
  pnh.param("report_period", report_period, report_period);
  Count count;
  auto on_message = [&count](const std_msgs::Float64MultiArray::ConstPtr&) {
    const Clock::time_point now = Clock::now();
    std::lock_guard<std::mutex> lock(count.mutex);
    if (count.started) {
      count.max_gap = std::max(count.max_gap, std::chrono::duration<double>(now - count.last).count());
      count.messages += 1;
    } else {
      count.started = true;
      count.first = now;
    }
    count.last = now;
  };
  ros::Subscriber sub = ros::NodeHandle().subscribe<std_msgs::Float64MultiArray>(
      topic, 1000, on_message, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::Publisher pub = pnh.advertise<std_msgs::Float64MultiArray>("count", 10);
  ros::WallTimer report = pnh.createWallTimer(ros::WallDuration(report_period), [&](const ros::WallTimerEvent&) {
    std_msgs::Float64MultiArray msg;
    {
      std::lock_guard<std::mutex> lock(count.mutex);
      if (!count.started) return;
      msg.data = {std::chrono::duration<double>(count.last - count.first).count(), count.messages, count.max_gap};
      count.max_gap = 0;  // the next report's gaps only
    }
    pub.publish(msg);
  });
  ros::spin();
  return 0;
}
