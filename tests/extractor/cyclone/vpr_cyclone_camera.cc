// vpr_cyclone_camera: a ROS 2 camera as rmw_cyclonedds_cpp would publish it, built on Eclipse Cyclone
// DDS's C API: sensor_msgs::msg::dds_::Image_ (bgr8) on rt/<camera>/image_raw with ROS 2's
// sensor-data QoS (best effort, keep last 5) or reliable. Publishes the given image files (decoded
// by OpenCV) or synthetic images, then stays until SIGINT/SIGTERM (or exits with --exit-when-done).
//
// Cyclone is configured only through CYCLONEDDS_URI (deploy/dds/cyclonedds-loopback.xml): without
// it a Cyclone participant would use multicast on the machine's network, so the program refuses.
#include <dds/dds.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ros2_image.h"
#include "util/command_line.h"
#include "util/flag_checks.h"

namespace {

using Clock = std::chrono::steady_clock;
using Millis = std::chrono::milliseconds;

struct Options {
  std::string camera;
  int domain = 0;
  bool reliable = false;     // false: ROS 2 sensor-data QoS (best effort)
  int depth = 5;             // keep-last depth (ROS 2 sensor data: 5)
  double rate_hz = 5;        // images per second
  int readers = 1;           // matched readers to wait for before publishing
  int wait_ms = 30000;       // limit of each wait (readers, start file, acknowledgements)
  std::string start_file;    // publish only once this file exists (the test's go signal)
  bool exit_when_done = false;
  int synthetic = 0;         // number of synthetic images (instead of files)
  std::string size = "960x540";   // WxH of the synthetic images
  int width = 960, height = 540;  // from size
  std::vector<std::string> files;
};

// Publishes each IMAGE (or N synthetic images) as bgr8 on rt/NAME/image_raw, image i with header.stamp
// {i + 1, 0}, once N readers matched and the start file exists (if given).
void Bind(CLI::App& app, Options* o) {
  app.add_option("--camera", o->camera, "camera name: publishes on rt/NAME/image_raw")->type_name("NAME")->required();
  app.add_option("--domain", o->domain, "DDS domain id (Cyclone)")->type_name("N")->check(vpr::InRange(0, 232));
  app.add_flag("--reliable", o->reliable, "reliable instead of ROS 2's sensor-data QoS (best effort)");
  app.add_option("--depth", o->depth, "keep-last depth")->type_name("N")->check(vpr::InRange(1, 100000));
  app.add_option("--rate-hz", o->rate_hz, "images per second")->type_name("R");
  app.add_option("--readers", o->readers, "matched readers to wait for before publishing")->type_name("N");
  app.add_option("--wait-ms", o->wait_ms, "limit of each wait (readers, start file, acknowledgements)")
      ->type_name("MS");
  app.add_option("--start-file", o->start_file, "publish only once this file exists (the test's go signal)")
      ->type_name("PATH");
  app.add_flag("--exit-when-done", o->exit_when_done, "exit once every image is published (and acknowledged)");
  app.add_option("--synthetic", o->synthetic, "number of synthetic images (instead of files)")->type_name("N");
  app.add_option("--size", o->size, "size of the synthetic images")
      ->type_name("WxH")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            int w = 0, h = 0;
            return std::sscanf(v.c_str(), "%dx%d", &w, &h) == 2 && w > 0 && h > 0 ? "" : "'" + v + "' is not WxH";
          },
          "", "size"));
  app.add_option("IMAGE", o->files, "image files to publish")->check(vpr::InputFile());
}

std::vector<cv::Mat> LoadImages(const Options& o) {
  std::vector<cv::Mat> images;
  for (const std::string& f : o.files) {
    cv::Mat m = cv::imread(f, cv::IMREAD_COLOR);
    if (m.empty()) {
      std::fprintf(stderr, "vpr_cyclone_camera: cannot read image '%s'\n", f.c_str());
      std::exit(1);
    }
    images.push_back(m);
  }
  for (int i = 0; i < o.synthetic; ++i) {
    cv::Mat m(o.height, o.width, CV_8UC3);
    cv::randu(m, cv::Scalar::all(0), cv::Scalar::all(256));
    images.push_back(m);
  }
  return images;
}

// SIGINT/SIGTERM are blocked in every thread (Cyclone's threads inherit the mask) and taken here:
// waits up to `timeout`; true when a stop signal arrived.
sigset_t StopSignals() {
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGINT);
  sigaddset(&s, SIGTERM);
  return s;
}
bool StopRequested(Millis timeout) {
  const sigset_t s = StopSignals();
  if (timeout.count() < 0) timeout = Millis(0);
  const timespec t{static_cast<time_t>(timeout.count() / 1000), static_cast<long>(timeout.count() % 1000) * 1000000};
  return sigtimedwait(&s, nullptr, &t) > 0;
}

// Waits until `pred()` holds, checking every 10 ms; false at the deadline or on a stop signal.
template <typename Pred>
bool WaitUntil(Pred pred, Millis timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!pred()) {
    if (Clock::now() >= deadline || StopRequested(Millis(10))) return false;
  }
  return true;
}

double MsSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

int Run(const Options& o, const std::vector<cv::Mat>& images) {
  const auto start = Clock::now();
  const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(o.domain), nullptr, nullptr);
  if (participant < 0) {
    std::fprintf(stderr, "vpr_cyclone_camera: cannot create a participant on domain %d: %s (check CYCLONEDDS_URI)\n",
                 o.domain, dds_strretcode(participant));
    return 1;
  }
  const std::string topic_name = "rt/" + o.camera + "/image_raw";
  const dds_entity_t topic =
      dds_create_topic(participant, &sensor_msgs_msg_dds__Image__desc, topic_name.c_str(), nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  if (o.reliable) dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  else dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, o.depth);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  const dds_entity_t writer = topic < 0 ? topic : dds_create_writer(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (writer < 0) {
    std::fprintf(stderr, "vpr_cyclone_camera: cannot create the writer on %s: %s\n", topic_name.c_str(),
                 dds_strretcode(writer));
    dds_delete(participant);
    return 1;
  }

  dds_publication_matched_status_t matched{};
  const bool found = WaitUntil(
      [&] { return dds_get_publication_matched_status(writer, &matched) == DDS_RETCODE_OK &&
                   matched.current_count >= static_cast<uint32_t>(o.readers); },
      Millis(o.wait_ms));
  if (!found) {
    std::fprintf(stderr, "vpr_cyclone_camera: %u of %d readers of %s matched within %d ms\n", matched.current_count,
                 o.readers, topic_name.c_str(), o.wait_ms);
    dds_delete(participant);
    return 1;
  }
  std::printf("vpr_cyclone_camera: matched %u reader(s) on %s after %.0f ms\n", matched.current_count,
              topic_name.c_str(), MsSince(start));
  std::fflush(stdout);
  if (!o.start_file.empty() &&
      !WaitUntil([&] { return ::access(o.start_file.c_str(), F_OK) == 0; }, Millis(o.wait_ms))) {
    std::fprintf(stderr, "vpr_cyclone_camera: start file %s did not appear within %d ms\n", o.start_file.c_str(),
                 o.wait_ms);
    dds_delete(participant);
    return 1;
  }

  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o.rate_hz));
  auto next = Clock::now();
  size_t published = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    const cv::Mat& m = images[i];
    sensor_msgs_msg_dds__Image_ msg{};
    msg.header.stamp.sec = static_cast<int32_t>(i + 1);
    msg.header.stamp.nanosec = 0;
    std::string frame_id = o.camera + "_optical";
    msg.header.frame_id = frame_id.data();
    msg.height = static_cast<uint32_t>(m.rows);
    msg.width = static_cast<uint32_t>(m.cols);
    char encoding[] = "bgr8";
    msg.encoding = encoding;
    msg.is_bigendian = 0;
    msg.step = static_cast<uint32_t>(m.cols * 3);
    std::vector<uint8_t> data(static_cast<size_t>(msg.step) * m.rows);
    for (int r = 0; r < m.rows; ++r) std::memcpy(data.data() + r * msg.step, m.ptr(r), msg.step);
    msg.data._buffer = data.data();
    msg.data._length = msg.data._maximum = static_cast<uint32_t>(data.size());
    msg.data._release = false;
    const dds_return_t rc = dds_write(writer, &msg);
    if (rc != DDS_RETCODE_OK) {
      std::fprintf(stderr, "vpr_cyclone_camera: write of image %zu failed: %s\n", i, dds_strretcode(rc));
    } else {
      ++published;
    }
    next += period;
    if (i + 1 < images.size() && StopRequested(std::chrono::duration_cast<Millis>(next - Clock::now()))) break;
  }
  if (o.reliable) dds_wait_for_acks(writer, DDS_MSECS(o.wait_ms));
  std::printf("vpr_cyclone_camera: published %zu of %zu images (%dx%d bgr8, %s) on %s\n", published, images.size(),
              images.empty() ? 0 : images[0].cols, images.empty() ? 0 : images[0].rows,
              o.reliable ? "reliable" : "best effort", topic_name.c_str());
  std::fflush(stdout);
  if (!o.exit_when_done) {
    while (!StopRequested(Millis(1000))) {
    }
  }
  dds_delete(participant);
  return published == images.size() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "A ROS 2 camera as rmw_cyclonedds_cpp would publish it (Cyclone DDS C API). Needs CYCLONEDDS_URI "
      "(e.g. file://.../deploy/dds/cyclonedds-loopback.xml).",
      "vpr_cyclone_camera"};
  vpr::SetUpCommandLine(app);
  Options options;
  Bind(app, &options);
  if (const std::optional<int> exit = vpr::ParseCommandLine(app, argc, argv)) return *exit;
  std::sscanf(options.size.c_str(), "%dx%d", &options.width, &options.height);
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri == nullptr || *uri == '\0') {
    std::fprintf(stderr,
                 "vpr_cyclone_camera: CYCLONEDDS_URI is not set; set it to file://<repo>/deploy/dds/"
                 "cyclonedds-loopback.xml (a default Cyclone participant would use multicast on the network)\n");
    return 2;
  }
  const sigset_t stop = StopSignals();
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);  // before Cyclone starts its threads
  const std::vector<cv::Mat> images = LoadImages(options);
  return Run(options, images);
}
