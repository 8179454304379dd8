// Raw camera samples (sensor_msgs::msg::Image): deserialized behind the decode guard (as the
// extractor reads them; a sample that fails to decode arrives marked), then converted as the extractor does (extractor/image_from_wire.h).
#include "ImagePubSubTypes.h"
#include "extractor/image_from_wire.h"
#include "fuzz_support.h"
#include "wire_fuzz.h"

VPR_FUZZ_TARGET {
  sensor_msgs::msg::Image message;
  // Fast DDS 2.9 hands even a sample that failed to decode to the reader (marked by the guard).
  (void)vpr::fuzz::DeserializeGuarded<sensor_msgs::msg::ImagePubSubType>(data, size, &message);
  const vpr::extractor::Expected<cv::Mat> image = vpr::extractor::ImageFromWire(message, 1 << 16);
  if (image.ok() && (image.value().type() != CV_8UC3 || static_cast<uint32_t>(image.value().cols) != message.width()))
    __builtin_trap();
  return 0;
}
