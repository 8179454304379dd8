#include "dds/participant.h"

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <filesystem>
#include <set>

#include "dds/credential_check.h"
#include "dds/security_properties.h"
#include "dds/topics.h"
#include "util/check.h"
#include "util/data_dir.h"


namespace vpr::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

void DdsOptions::Check() const {
  VPR_CHECK(domain >= 0 && domain <= kMaxDomainId, "--domain: ", domain, " is outside 0..", kMaxDomainId);
  VPR_CHECK(!profile.empty(), "DDS participant profile name is empty");
  CheckNamespace(topic_namespace);
}

std::string ProfilesFile(const DdsOptions& options) {
  if (!options.profiles_file.empty()) return options.profiles_file;
  const char* env = std::getenv("VPR_DDS_PROFILES");
  if (env && *env) return env;
  return DataDir("dds") + "/loopback.xml";
}

std::string SecurityDir(const DdsOptions& options) {
  std::string dir = options.security_dir;
  if (dir.empty()) {
    const char* env = std::getenv("VPR_DDS_SECURITY");
    if (env) dir = env;
  }
  return dir == "none" ? "" : dir;
}

namespace {
// Fast DDS applies XML profiles only once they are loaded (shared/notes: the default profile is not
// picked up from FASTRTPS_DEFAULT_PROFILES_FILE until load_profiles()); load each file once.
void LoadProfilesOnce(const std::string& file) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(file)) return;
  VPR_CHECK(std::filesystem::is_regular_file(file), "DDS profiles file '", file,
            "' not found (set VPR_DDS_PROFILES or --dds-profiles)");
  const ReturnCode_t rc = fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file);
  VPR_CHECK(rc == ReturnCode_t::RETCODE_OK, "Fast DDS could not load profiles file '", file, "' (invalid XML?)");
  loaded.insert(file);
}
}  // namespace

Participant::Participant(const DdsOptions& options, const std::string& name)
    : monitor_(std::make_unique<AuthenticationMonitor>(name)), name_(name) {
  options.Check();
  const std::string file = ProfilesFile(options);
  LoadProfilesOnce(file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  VPR_CHECK(factory->get_participant_qos_from_profile(options.profile, qos) == ReturnCode_t::RETCODE_OK,
            "DDS participant profile '", options.profile, "' not found in '", file, "'");
  VPR_CHECK(!qos.transport().use_builtin_transports && !qos.transport().user_transports.empty(),
            "DDS profile '", options.profile, "' in '", file,
            "' enables Fast DDS's built-in transports; vpr profiles must list their transports explicitly");
  qos.name(name);
  // A folder's credentials go on top of the profile; a secure profile's own are checked the same way.
  const std::string security_dir = SecurityDir(options);
  if (!security_dir.empty()) {
    security_ = SecurityFilesIn(security_dir);
    SetSecurityProperties(*security_, qos);
  } else {
    security_ = SecurityFilesOfProfile(qos, options.profile);
  }
  if (security_) {
    CheckCredentials(*security_, options.domain);
    monitor_->Start();
  }
  // No DDS status on the participant's listener: events of readers and writers stay with their own.
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(options.domain), qos, monitor_.get(),
                                             fdds::StatusMask::none());
  VPR_CHECK(participant_ != nullptr, "cannot create DDS participant '", name, "' on domain ", options.domain,
            " with profile '", options.profile, "'",
            security_ ? " and the DDS-Security credentials " + security_->certificate +
                            " (they passed vpr's checks; Fast DDS's log above says what it refused)"
                      : std::string());
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    Fail("cannot create the DDS publisher/subscriber of participant '", name, "'");
  }
}

Participant::~Participant() {
  monitor_->Stop();  // no refusal callback into a caller that is going away
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::GetTopic(const std::string& topic_name, fdds::TypeSupport type) {
  const auto it = topics_.find(topic_name);
  if (it != topics_.end()) return it->second;
  const std::string type_name = type.get_type_name();
  VPR_CHECK(participant_->register_type(type) == ReturnCode_t::RETCODE_OK || participant_->find_type(type_name),
            "participant '", name_, "': cannot register DDS type '", type_name, "'");
  fdds::Topic* topic = participant_->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  VPR_CHECK(topic != nullptr, "participant '", name_, "': cannot create topic '", topic_name, "' of type '",
            type_name, "'");
  topics_[topic_name] = topic;
  return topic;
}

fdds::DataWriter* Participant::CreateWriter(fdds::Topic* topic, const fdds::DataWriterQos& qos,
                                            fdds::DataWriterListener* listener) {
  fdds::DataWriter* w = publisher_->create_datawriter(topic, qos, listener);
  VPR_CHECK(w != nullptr, "participant '", name_, "': cannot create a writer on '", topic->get_name(), "' (",
            EndpointHint(), ")");
  return w;
}

fdds::DataReader* Participant::CreateReader(fdds::Topic* topic, const fdds::DataReaderQos& qos,
                                            fdds::DataReaderListener* listener) {
  fdds::DataReader* r = subscriber_->create_datareader(topic, qos, listener);
  VPR_CHECK(r != nullptr, "participant '", name_, "': cannot create a reader on '", topic->get_name(), "' (",
            EndpointHint(), ")");
  return r;
}

std::string Participant::EndpointHint() const {
  if (!security_) return "inconsistent QoS?";
  return "not granted by the DDS-Security permissions '" + security_->permissions + "'? inconsistent QoS?";
}

bool Participant::UsesProfileTransportsOnly() const {
  fdds::DomainParticipantQos qos = participant_->get_qos();
  return !qos.transport().use_builtin_transports && !qos.transport().user_transports.empty();
}

}  // namespace vpr::dds
