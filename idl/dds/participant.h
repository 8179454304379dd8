// A DDS participant created from the project's XML profile (deploy/dds/), never from built-in
// defaults: a default participant would send multicast out of every interface. Owns the publisher,
// subscriber, topics, writers and readers it creates and deletes them all on destruction. With a
// DDS-Security folder it runs secured, after checking the credentials itself (docs/security.md).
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
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "dds/authentication_monitor.h"
#include "dds/security_files.h"

namespace vpr::dds {

// The largest DDS domain id: RTPS port numbers (7400 + 250 x domain + ...) must fit in 16 bits.
constexpr int kMaxDomainId = 232;

// Bound to the command line by AddDdsFlags (dds/dds_flags.h).
struct DdsOptions {
  int domain = 0;             // --domain: DDS domain id, 0..kMaxDomainId (tests give each run its own)
  // --dds-profiles: Fast DDS XML; empty = $VPR_DDS_PROFILES, else loopback.xml in <prefix>/share/vpr/dds
  // (util/data_dir.h)
  std::string profiles_file;
  std::string profile =
      "loopback";  // --dds-profile: participant profile in that file: loopback | lan | ds_client | ...
  std::string topic_namespace{};  // ROS 2 namespace of the vpr topics (dds/topics.h); empty = none
  // --security: DDS-Security folder; "" = $VPR_DDS_SECURITY, else unsecured; "none" = unsecured.
  std::string security_dir = "";
  void Check() const;
};

// The XML profiles file `options` resolves to.
std::string ProfilesFile(const DdsOptions& options);
// The DDS-Security folder `options` resolves to; "" = unsecured.
std::string SecurityDir(const DdsOptions& options);

// Not thread-safe for creation calls (do them at start-up); the entities it returns are used as
// Fast DDS allows (writers and readers are thread-safe).
class Participant {
 public:
  // Throws vpr::Error naming the file, profile or entity that failed; secured, also naming the
  // credential file that is missing or invalid (checked before Fast DDS sees them).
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

  // DDS-Security: whether this participant runs secured (a folder or a secure profile), and the
  // distinct remote participants it authenticated / refused so far (always 0 unsecured; refused
  // includes those discovered and not authenticated within the grace period, AuthenticationMonitor).
  bool secured() const { return security_.has_value(); }
  uint64_t authenticated_participants() const { return monitor_->authenticated(); }
  uint64_t refused_participants() const { return monitor_->refused(); }
  // Called once per refused participant (GUID prefix, reason), on a Fast DDS or monitor thread (must
  // not block); empty restores the default line on stderr.
  void OnRefusedParticipant(AuthenticationMonitor::RefusedCallback callback) {
    monitor_->SetRefusedCallback(std::move(callback));
  }
  // How long a discovered participant may take to authenticate (default 10 s).
  void SetAuthenticationGrace(std::chrono::milliseconds grace) { monitor_->set_grace(grace); }

 private:
  std::string EndpointHint() const;

  std::unique_ptr<AuthenticationMonitor> monitor_;  // outlives participant_ (deleted first)
  std::optional<SecurityFiles> security_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::string name_;
};

}  // namespace vpr::dds
