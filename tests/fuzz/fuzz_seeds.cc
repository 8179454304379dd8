// Writes the seed corpus of every fuzz target into OUT/<target>/ (usage: fuzz_seeds OUT): valid
// inputs built the way the tests build them, plus a few damaged ones, so that the fuzzers start deep
// in each format. Nothing binary is committed; this runs after every build of the fuzz project.
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>
#include <vector>

#include "CommandPubSubTypes.h"
#include "CompressedImagePubSubTypes.h"
#include "DescriptorPubSubTypes.h"
#include "ImagePubSubTypes.h"
#include "db/database_file.h"
#include "db/journal.h"
#include "db/journal_format.h"
#include "io/byte_io.h"
#include "io/descriptor_file.h"
#include "io/vocabulary_file.h"
#include "rerank/region_code.h"
#include "testing/png_bomb.h"

namespace fs = std::filesystem;
using vpr::ReferenceId;

namespace {

std::string out_root;

void Seed(const std::string& target, const std::string& name, const std::vector<uint8_t>& bytes) {
  fs::create_directories(out_root + "/" + target);
  std::ofstream(out_root + "/" + target + "/" + name, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}
void Seed(const std::string& target, const std::string& name, const std::string& text) {
  Seed(target, name, std::vector<uint8_t>(text.begin(), text.end()));
}

std::vector<uint8_t> Cut(std::vector<uint8_t> bytes, size_t keep) {
  bytes.resize(std::min(keep, bytes.size()));
  return bytes;
}
std::vector<uint8_t> Flip(std::vector<uint8_t> bytes, size_t at) {
  if (!bytes.empty()) bytes[at % bytes.size()] ^= 0x20;
  return bytes;
}

vpr::VladDescriptor Descriptor(std::mt19937& rng, int V, int K, int words) {
  vpr::VladDescriptor d;
  d.V = V;
  d.K = K;
  std::vector<int> all(V);
  for (int i = 0; i < V; ++i) all[i] = i;
  std::shuffle(all.begin(), all.end(), rng);
  d.words.assign(all.begin(), all.begin() + std::min(words, V));
  std::sort(d.words.begin(), d.words.end());
  std::normal_distribution<float> normal;
  for (size_t i = 0; i < d.words.size() * static_cast<size_t>(K); ++i) d.values.push_back(normal(rng));
  return d;
}

// A valid region signature of `count` regions (boxes within a 13 x 13 map) with `code_bytes`-byte codes.
vpr::RegionSignature Regions(std::mt19937& rng, int count, int code_bytes) {
  vpr::RegionSignature g;
  g.count = count;
  g.code_bytes = code_bytes;
  std::uniform_int_distribution<int> cell(0, 12), byte(0, 255);
  for (int i = 0; i < count; ++i) {
    const int r0 = cell(rng), c0 = cell(rng);
    const int r1 = r0 + 1 + cell(rng) % (13 - r0), c1 = c0 + 1 + cell(rng) % (13 - c0);
    for (int v : {r0, r1, c0, c1}) g.boxes.push_back(static_cast<uint8_t>(v));
  }
  for (int i = 0; i < count * code_bytes; ++i) g.codes.push_back(static_cast<uint8_t>(byte(rng)));
  return g;
}

// Every field of a version 2 record in use somewhere: frame_id, an own key or the default one, and
// region signatures (none, a few short codes, the shipped code's size).
vpr::ReferenceInfo Info(ReferenceId id) {
  std::mt19937 rng(static_cast<unsigned>(100 + id));
  vpr::ReferenceInfo info;
  info.id = id;
  info.source = "robot-" + std::to_string(id % 3);
  info.frame = static_cast<int64_t>(id) * 3;
  info.stamp_ns = 1700000000000000000 + static_cast<int64_t>(id);
  info.frame_id = id % 2 ? "camera_" + std::to_string(id % 4) : "";
  info.key = id % 3 == 1 ? "trip-" + std::to_string(id) : vpr::DefaultReferenceKey(info.source, info.frame);
  info.metadata = id % 2 ? "{\"file\":\"Image" + std::to_string(id) + ".jpg\"}" : "";
  if (id % 3 == 1) info.regions = Regions(rng, 3, vpr::kRegionCodeBytes);
  if (id % 3 == 2) info.regions = Regions(rng, 2, 5);
  return info;
}

// A version 1 (layout 1) reference record: no frame_id, key or regions (docs/formats.md).
void WriteRecordV1(vpr::ByteWriter& w, const vpr::ReferenceInfo& info, const vpr::VladDescriptor& d) {
  w.U64(info.id);
  w.String(info.source);
  w.U64(static_cast<uint64_t>(info.frame));
  w.U64(static_cast<uint64_t>(info.stamp_ns));
  w.String(info.metadata);
  w.U32(static_cast<uint32_t>(d.words.size()));
  for (vpr::WordId u : d.words) w.I32(u);
  w.Floats(d.values.data(), d.values.size());
}

// The u32 at `at` replaced.
void PutU32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<uint8_t>(v >> (8 * i));
}
void ResealTrailingCrc(std::vector<uint8_t>& b) { PutU32(b, b.size() - 4, vpr::Crc32(b.data(), b.size() - 4)); }

std::vector<uint8_t> FileBytes(const std::string& path) { return vpr::ReadFileBytes(path); }

void Vocabularies() {
  std::mt19937 rng(1);
  for (const auto& [V, K] : std::vector<std::pair<int, int>>{{2, 3}, {4, 8}, {16, 8}}) {
    std::normal_distribution<float> normal;
    std::vector<float> centroids(static_cast<size_t>(V) * K);
    for (float& c : centroids) c = normal(rng);
    const std::vector<uint8_t> bytes =
        vpr::SerializeVocabulary(vpr::Vocabulary({"squeezenet1.1_places365", "fire7/concat", 400, 1.f}, V, K, centroids));
    const std::string name = "V" + std::to_string(V) + "K" + std::to_string(K);
    Seed("vocabulary", name, bytes);
    Seed("vocabulary", name + "-cut", Cut(bytes, bytes.size() / 2));
  }
}

void DescriptorFiles(const std::string& scratch) {
  std::mt19937 rng(2);
  vpr::DescriptorSet set;
  set.vocabulary_id = "0a1b2c3d";
  set.normalization = "global";
  set.V = 16;
  set.K = 8;
  for (int i = 0; i < 4; ++i) {
    set.names.push_back("Image00" + std::to_string(i) + ".jpg");
    set.descriptors.push_back(Descriptor(rng, 16, 8, i));
  }
  vpr::WriteDescriptorSet(scratch + "/d.vdesc", set);
  const std::vector<uint8_t> bytes = FileBytes(scratch + "/d.vdesc");
  Seed("descriptor_file", "four", bytes);
  Seed("descriptor_file", "flipped", Flip(bytes, bytes.size() / 2));
  // Version 1: the same without the (empty) region code string, version field 1.
  std::vector<uint8_t> v1(bytes.begin(), bytes.end() - 8);
  v1.resize(v1.size() + 4);
  PutU32(v1, 8, 1);
  ResealTrailingCrc(v1);
  Seed("descriptor_file", "four-v1", v1);
  // Version 2 with region signatures: the code in use, one signature per descriptor (one empty).
  set.region_code = vpr::kRegionCodeName;
  for (int i = 0; i < 4; ++i) set.signatures.push_back(i == 1 ? vpr::RegionSignature{} : Regions(rng, i + 1, vpr::kRegionCodeBytes));
  vpr::WriteDescriptorSet(scratch + "/s.vdesc", set);
  const std::vector<uint8_t> signed_bytes = FileBytes(scratch + "/s.vdesc");
  Seed("descriptor_file", "four-signatures", signed_bytes);
  Seed("descriptor_file", "signatures-cut", Cut(signed_bytes, signed_bytes.size() - 40));
}

std::unique_ptr<vpr::ReferenceDatabase> SmallDatabase() {
  vpr::DatabaseOptions o;
  o.vocabulary_id = "0a1b2c3d";
  o.V = 16;
  o.K = 8;
  o.threads = 1;
  std::unique_ptr<vpr::ReferenceDatabase> db = vpr::CreateDatabase(o);
  std::mt19937 rng(3);
  for (ReferenceId id = 1; id <= 5; ++id) db->Add(Info(id), Descriptor(rng, 16, 8, static_cast<int>(id % 4)));
  db->Remove(2);
  return db;
}

void Snapshots(const std::string& scratch) {
  vpr::WriteDatabase(scratch + "/s.vdb", *SmallDatabase());
  const std::vector<uint8_t> bytes = FileBytes(scratch + "/s.vdb");
  Seed("snapshot", "four", bytes);
  Seed("snapshot", "cut", Cut(bytes, bytes.size() - 7));
  vpr::DatabaseOptions o;
  o.vocabulary_id = "empty";
  o.V = 3;
  o.K = 2;
  vpr::WriteDatabase(scratch + "/e.vdb", *vpr::CreateDatabase(o));
  Seed("snapshot", "empty", FileBytes(scratch + "/e.vdb"));
  // Version 1 (still read): the same references in layout 1, header as docs/formats.md lays it out.
  const std::unique_ptr<vpr::ReferenceDatabase> db = SmallDatabase();
  vpr::ByteWriter w;
  w.Bytes("VPRREFDB", 8);
  w.U32(1);
  w.U64(0);  // file size, patched below
  w.String(db->vocabulary_id());
  w.U32(static_cast<uint32_t>(db->V()));
  w.U32(static_cast<uint32_t>(db->K()));
  const size_t next_at = w.bytes().size();
  w.U64(0);
  w.U64(db->size());
  const ReferenceId next = db->VisitAll([&](const vpr::ReferenceInfo& info, const vpr::VladDescriptor& d) {
    WriteRecordV1(w, info, d);
  });
  w.U32(0);
  std::vector<uint8_t> v1 = std::move(w.bytes());
  PutU32(v1, 12, static_cast<uint32_t>(v1.size()));
  PutU32(v1, next_at, static_cast<uint32_t>(next));
  ResealTrailingCrc(v1);
  Seed("snapshot", "four-v1", v1);
}

void Journals(const std::string& scratch) {
  const std::string path = scratch + "/j.log";
  vpr::JournalHeader header;
  header.vocabulary_id = "0a1b2c3d";
  header.V = 16;
  header.K = 8;
  vpr::CreateJournalFile(path, header);
  std::mt19937 rng(4);
  std::vector<std::vector<uint8_t>> records;
  for (ReferenceId id = 1; id <= 3; ++id) records.push_back(vpr::EncodeJournalAdd(Info(id), Descriptor(rng, 16, 8, static_cast<int>(id))));
  records.push_back(vpr::EncodeJournalRemove(2));
  records.push_back(vpr::EncodeJournalRemoveSource("robot-1"));
  {
    vpr::JournalWriter writer(path, 1);
    writer.AppendAll(records);
  }
  const std::vector<uint8_t> bytes = FileBytes(path);
  Seed("journal", "five", bytes);
  Seed("journal", "torn", Cut(bytes, bytes.size() - 5));
  Seed("journal", "middle", Flip(bytes, bytes.size() / 2));
  for (size_t i = 0; i < records.size(); ++i) {
    std::vector<uint8_t> payload(records[i].begin() + vpr::kJournalFrameBytes - 1, records[i].end());  // type + payload
    Seed("journal_record", "record" + std::to_string(i), payload);
  }
  // Version 1 (still read): header version 1 (its CRC recomputed), ADDs in layout 1.
  std::vector<uint8_t> v1 = vpr::EncodeJournalHeader(header);
  PutU32(v1, 8, 1);
  ResealTrailingCrc(v1);
  std::mt19937 rng1(6);
  std::vector<std::vector<uint8_t>> records_v1;
  for (ReferenceId id = 1; id <= 3; ++id) {
    vpr::ByteWriter w;
    WriteRecordV1(w, Info(id), Descriptor(rng1, 16, 8, static_cast<int>(id)));
    const std::vector<uint8_t>& p = w.bytes();
    vpr::ByteWriter frame;
    frame.U32(vpr::JournalRecordCrc(vpr::JournalRecordType::kAdd, p.data(), static_cast<uint32_t>(p.size())));
    frame.U32(static_cast<uint32_t>(p.size()));
    const uint8_t add = static_cast<uint8_t>(vpr::JournalRecordType::kAdd);
    frame.Bytes(&add, 1);
    std::vector<uint8_t> record = std::move(frame.bytes());
    record.insert(record.end(), p.begin(), p.end());
    records_v1.push_back(record);
    // journal_record: a first byte with the high bit set decodes as version 1.
    std::vector<uint8_t> typed(1, static_cast<uint8_t>(0x80 | static_cast<uint8_t>(vpr::JournalRecordType::kAdd)));
    typed.insert(typed.end(), p.begin(), p.end());
    Seed("journal_record", "record-v1-" + std::to_string(id), typed);
  }
  records_v1.push_back(vpr::EncodeJournalRemove(2));
  for (const std::vector<uint8_t>& r : records_v1) v1.insert(v1.end(), r.begin(), r.end());
  Seed("journal", "four-v1", v1);
  Seed("journal", "middle-v1", Flip(v1, v1.size() / 2));
  Seed("journal", "torn-v1", Cut(v1, v1.size() - 3));
}

void ModelSpecs() {
  for (const auto& entry : fs::directory_iterator(std::string(VPR_SOURCE_DIR) + "/deploy/models"))
    if (entry.path().extension() == ".model") Seed("model_spec", entry.path().filename().string(), FileBytes(entry.path().string()));
}

void AnswersCsv() {
  Seed("answers_csv", "two",
       "source,frame,reference_id,reference_source,reference_frame,score,known_place,error\n"
       "day_left,0,17,night_right,2,0.2500,1,\n"
       "day_left,1,,,,,0,\"no \"\"match\"\"\"\n");
}

cv::Mat Picture(int rows, int cols) {
  cv::Mat m(rows, cols, CV_8UC3);
  cv::randu(m, 0, 255);
  return m;
}

std::vector<uint8_t> Encode(const std::string& extension, const cv::Mat& image) {
  std::vector<uint8_t> bytes;
  cv::imencode(extension, image, bytes);
  return bytes;
}

void Images() {
  const cv::Mat picture = Picture(24, 32);
  for (const std::string extension : {".jpg", ".png", ".bmp", ".ppm", ".pgm", ".tif"}) {
    const cv::Mat image = extension == ".pgm" ? cv::Mat(24, 32, CV_8UC1, cv::Scalar(90)) : picture;
    Seed("image", extension.substr(1), Encode(extension, image));
  }
  const std::vector<uint8_t> jpeg = Encode(".jpg", picture);
  Seed("image", "truncated.jpg", Cut(jpeg, jpeg.size() * 6 / 10));
  Seed("image", "bomb.png", vpr::testing::PngBomb(40, 30));
}

template <typename Type, typename Message>
std::vector<uint8_t> Serialized(Message message) {
  Type type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&message)());
  type.serialize(&message, &payload);
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

void WireSamples() {
  std::mt19937 rng(5);
  for (uint8_t role : {vpr::msg::ROLE_REFERENCE, vpr::msg::ROLE_QUERY}) {
    const vpr::VladDescriptor d = Descriptor(rng, 16, 8, 3);
    vpr::msg::Descriptor m;
    m.client_id("fuzz-client");
    m.sequence_number(7);
    m.source("cam0");
    m.frame(42);
    m.vocabulary_id("0a1b2c3d");
    m.num_words(16);
    m.dim(8);
    m.role(role);
    m.words(std::vector<int32_t>(d.words.begin(), d.words.end()));
    m.values(d.values);
    m.metadata("{\"file\":\"Image042.jpg\"}");
    if (role == vpr::msg::ROLE_QUERY) {
      m.top_k(3);
      m.include_sources({"map"});
      m.exclude_recent_frames(5);
    }
    Seed("wire_descriptor", role == vpr::msg::ROLE_QUERY ? "query" : "enrol",
         Serialized<vpr::msg::DescriptorPubSubType>(m));
  }
  for (const auto& [command, argument] : std::vector<std::pair<std::string, std::string>>{
           {"save", ""}, {"ping", ""}, {"remove", "42"}, {"remove_source", "robot-1"}}) {
    vpr::msg::Command c;
    c.client_id("fuzz-client");
    c.sequence_number(3);
    c.command(command);
    c.argument(argument);
    Seed("wire_command", command, Serialized<vpr::msg::CommandPubSubType>(c));
  }
  for (const auto& [encoding, bytes_per_pixel] : std::vector<std::pair<std::string, int>>{
           {"bgr8", 3}, {"rgba8", 4}, {"mono8", 1}, {"mono16", 2}}) {
    sensor_msgs::msg::Image image;
    image.width(4);
    image.height(3);
    image.encoding(encoding);
    image.step(static_cast<uint32_t>(4 * bytes_per_pixel + 2));  // padded rows
    image.data(std::vector<uint8_t>(image.step() * 3, 77));
    Seed("wire_image", encoding, Serialized<sensor_msgs::msg::ImagePubSubType>(image));
  }
  for (const std::string extension : {".jpg", ".png"}) {
    sensor_msgs::msg::CompressedImage image;
    image.format(extension.substr(1));
    image.data(Encode(extension, Picture(12, 16)));
    Seed("wire_compressed_image", extension.substr(1), Serialized<sensor_msgs::msg::CompressedImagePubSubType>(image));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds OUT\n");
    return 2;
  }
  out_root = argv[1];
  const std::string scratch = out_root + "/.scratch";
  fs::remove_all(out_root);
  fs::create_directories(scratch);
  Vocabularies();
  DescriptorFiles(scratch);
  Snapshots(scratch);
  Journals(scratch);
  ModelSpecs();
  AnswersCsv();
  Images();
  WireSamples();
  fs::remove_all(scratch);
  return 0;
}
