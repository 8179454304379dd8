// A DDS participant created from the project's XML profile (deploy/dds/), never from built-in
// defaults: a default participant would send multicast out of every interface. Owns the publisher,
// subscriber, topics, writers and readers it creates and deletes them all on destruction.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>
#include <string>

namespace vpr::dds {

// The largest DDS domain id: RTPS port numbers (7400 + 250 x domain + ...) must fit in 16 bits.
constexpr int kMaxDomainId = 232;

// Bound to the command line by AddDdsFlags (dds/dds_flags.h).
struct DdsOptions {
  int domain = 0;             // --domain: DDS domain id, 0..kMaxDomainId (tests give each run its own)
  std::string profiles_file;  // --dds-profiles: Fast DDS XML; empty = $VPR_DDS_PROFILES, else deploy/dds/loopback.xml
  std::string profile =
      "loopback";  // --dds-profile: participant profile in that file: loopback | lan | ds_client | ...
  void Check() const;
};

// The XML profiles file `options` resolves to.
std::string ProfilesFile(const DdsOptions& options);

// Not thread-safe for creation calls (do them at start-up); the entities it returns are used as
// Fast DDS allows (writers and readers are thread-safe).
class Participant {
 public:
  // Throws vpr::Error naming the file, profile or entity that failed.
  Participant(const DdsOptions& options, const std::string& name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }

  // Registers the type on first use; the same topic name returns the same Topic.
  eprosima::fastdds::dds::Topic* GetTopic(const std::string& topic_name, eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::DataWriter* CreateWriter(eprosima::fastdds::dds::Topic* topic,
                                                   const eprosima::fastdds::dds::DataWriterQos& qos,
                                                   eprosima::fastdds::dds::DataWriterListener* listener = nullptr);
  eprosima::fastdds::dds::DataReader* CreateReader(eprosima::fastdds::dds::Topic* topic,
                                                   const eprosima::fastdds::dds::DataReaderQos& qos,
                                                   eprosima::fastdds::dds::DataReaderListener* listener = nullptr);

  // True when the participant runs only the profile's transports (no built-in UDP on every
  // interface): tests assert it.
  bool UsesProfileTransportsOnly() const;

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::string name_;
};

}  // namespace vpr::dds
