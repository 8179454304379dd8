// Compressed camera samples (sensor_msgs::msg::CompressedImage): deserialized behind the decode
// guard, then decoded as the extractor does (extractor/image_from_wire.h: header, pixel limit, strict JPEG, OpenCV).
#include "CompressedImagePubSubTypes.h"
#include "extractor/image_from_wire.h"
#include "fuzz_support.h"
#include "wire_fuzz.h"

VPR_FUZZ_TARGET {
  sensor_msgs::msg::CompressedImage message;
  // Fast DDS 2.9 hands even a sample that failed to decode to the reader (marked by the guard).
  (void)vpr::fuzz::DeserializeGuarded<sensor_msgs::msg::CompressedImagePubSubType>(data, size, &message);
  const vpr::extractor::Expected<cv::Mat> image = vpr::extractor::ImageFromWire(message, 1 << 16);
  if (image.ok() && image.value().type() != CV_8UC3) __builtin_trap();
  return 0;
}
