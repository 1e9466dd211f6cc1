#include "hx/core/participant.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <spdlog/spdlog.h>
#include <tinyxml2.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>

#include "hx/core/config_path.h"
#include "hx/core/security.h"

namespace hx {

namespace dds = eprosima::fastdds::dds;

namespace {

std::string known_profiles() {
  std::string out;
  for (const char* p : kQosProfiles) out += std::string(out.empty() ? "" : ", ") + p;
  return out;
}

// Fast DDS's own log (errors and warnings: a refused reader, a profile it
// cannot parse) on stderr, not in a tool's stdout (hx topics --json, hx echo).
void log_middleware_to_stderr_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    eprosima::fastdds::dds::Log::ClearConsumers();
    eprosima::fastdds::dds::Log::RegisterConsumer(std::make_unique<eprosima::fastdds::dds::StdoutErrConsumer>());
  });
}

// The name to load `file` under: FASTRTPS_DEFAULT_PROFILES_FILE's when that
// names the same file by another path (the build tree's share/hx/config is a
// link to config/: hx/core/config_path.h), since Fast DDS loads a file name
// once and the same profiles twice would be refused.
std::string name_fast_dds_loads(const std::string& file) {
  const char* other = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  std::error_code ec;
  if (other && *other && file != other && std::filesystem::equivalent(file, other, ec)) return other;
  return file;
}

// Loads each profiles file once per process (the factory keeps them).
void load_profiles_once(const std::string& file) {
  static std::mutex mutex;
  static std::map<std::string, bool> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(file)) return;
  if (!std::ifstream(file)) throw DdsError("DDS profiles file '" + file + "' not found (set --dds-profiles or HX_DDS_PROFILES)");
  if (dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(name_fast_dds_loads(file)) !=
      ReturnCode_t::RETCODE_OK)
    throw DdsError("DDS profiles file '" + file + "' could not be loaded (see the Fast DDS error above)" +
                   [&] {
                     const char* other = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
                     return other && *other && file != other
                                ? std::string("; FASTRTPS_DEFAULT_PROFILES_FILE=") + other +
                                      " was loaded first, and profiles of the same names cannot be loaded twice: "
                                      "unset it, or point it at " + file
                                : std::string();
                   }());
  loaded[file] = true;
}

}  // namespace

std::string default_profiles_file() {
  if (const char* env = std::getenv("HX_DDS_PROFILES"); env && *env) return env;
  return default_config_path("dds/hx_profiles.xml");
}

std::vector<std::string> participant_profiles_in(const std::string& file) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS)
    throw DdsError("DDS profiles file '" + file + "': " + (doc.ErrorStr() ? doc.ErrorStr() : "cannot be read"));
  // <profiles> at the top, or inside <dds> (both are Fast DDS layouts).
  const tinyxml2::XMLElement* profiles = doc.FirstChildElement("profiles");
  if (!profiles)
    if (const tinyxml2::XMLElement* dds_root = doc.FirstChildElement("dds"))
      profiles = dds_root->FirstChildElement("profiles");
  std::vector<std::string> names;
  if (!profiles) return names;
  for (const tinyxml2::XMLElement* e = profiles->FirstChildElement("participant"); e;
       e = e->NextSiblingElement("participant"))
    if (const char* name = e->Attribute("profile_name")) names.emplace_back(name);
  return names;
}

std::string choose_participant_profile(const std::string& file, bool observer) {
  const std::vector<std::string> defined = participant_profiles_in(file);
  std::vector<std::string> wanted = {"hx_lab", "hx_loopback"};
  if (observer) wanted.insert(wanted.begin(), "hx_lab_observer");
  for (const std::string& w : wanted)
    for (const std::string& d : defined)
      if (w == d) return w;
  std::string tried, there;
  for (const std::string& w : wanted) tried += (tried.empty() ? "" : ", ") + w;
  for (const std::string& d : defined) there += (there.empty() ? "" : ", ") + d;
  throw DdsError("DDS profiles file '" + file + "' defines none of the participant profiles " + tried +
                 " (it has: " + (there.empty() ? "none" : there) + "); name one with --dds-participant");
}

Participant::Participant(const ParticipantOptions& options, dds::DomainParticipantListener* listener)
    : options_(options) {
  log_middleware_to_stderr_once();
  if (options_.profiles_file.empty()) options_.profiles_file = default_profiles_file();
  load_profiles_once(options_.profiles_file);
  if (options_.participant_profile.empty())
    options_.participant_profile = choose_participant_profile(options_.profiles_file, options_.observer);
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options_.participant_profile, qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError("unknown participant profile '" + options_.participant_profile + "' in " + options_.profiles_file);
  qos.name(options_.name);
  // DDS Security when the process is given a security directory
  // (--security / $HX_SECURITY_DIR): never a silent run without it.
  std::string secure;
  if (const char* dir = std::getenv("HX_SECURITY_DIR"); dir && *dir) {
    const security::Files files = security::files_for(std::filesystem::absolute(dir).lexically_normal().string(),
                                                      security::identity_for(options_.name, options_.observer));
    security::check(files);
    security::check_domain(files, options_.domain_id);
    security::apply(files, qos);
    secure = " with DDS Security, identity '" + files.identity + "' of " + files.dir +
             " (its permissions or the governance were refused: see the Fast DDS error above)";
  }
  // Discovery callbacks reach `listener` whatever the mask; none keeps the
  // participant listener out of every endpoint status.
  participant_ = factory->create_participant(options_.domain_id, qos, listener, dds::StatusMask::none());
  if (!participant_)
    throw DdsError("cannot create a DDS participant on domain " + std::to_string(options_.domain_id) +
                   " with profile '" + options_.participant_profile + "'" + secure);
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw DdsError("cannot create the DDS publisher/subscriber");
}

Participant::~Participant() {
  // Endpoints are owned by Writer/Reader objects, which must be gone by now;
  // anything left (e.g. after an exception) goes with the participant.
  if (participant_) {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

dds::Topic& Participant::topic(const std::string& name, dds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name())
      throw DdsError("topic '" + name + "' is already used with type " + it->second->get_type_name() +
                     ", not " + type.get_type_name());
    return *it->second;
  }
  if (participant_->find_type(type.get_type_name()).empty() &&
      type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot register type " + type.get_type_name());
  dds::Topic* topic = participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (!topic) throw DdsError("cannot create topic '" + name + "' of type " + type.get_type_name());
  topics_[name] = topic;
  return *topic;
}

dds::DataWriterQos Participant::writer_qos(const std::string& profile) const {
  dds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError("unknown QoS profile '" + profile + "' in " + options_.profiles_file + " (known: " +
                   known_profiles() + ")");
  return qos;
}

dds::DataReaderQos Participant::reader_qos(const std::string& profile) const {
  dds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError("unknown QoS profile '" + profile + "' in " + options_.profiles_file + " (known: " +
                   known_profiles() + ")");
  return qos;
}

}  // namespace hx
