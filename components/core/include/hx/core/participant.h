// The DDS participant of an hx process, created from the project's XML
// profiles (config/dds/hx_profiles.xml), with one publisher and one
// subscriber, and the named endpoint QoS profiles of the design:
// control_fast, control_slow, latched, diagnostics.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hx {

/// The endpoint QoS profiles every hx profiles file must define.
inline constexpr std::array<const char*, 4> kQosProfiles = {"control_fast", "control_slow", "latched",
                                                             "diagnostics"};

/// The deadline an hx reader of a profile watches (hx/core/deadline_watch.h;
/// the profiles carry no DDS deadline): control_fast 2 ms (two 1 kHz
/// periods), control_slow 100 ms (three 30 Hz periods); 0 for latched and
/// diagnostics (on change), and for any other profile.
constexpr int64_t input_deadline_ns(std::string_view profile) {
  if (profile == "control_fast") return 2'000'000;
  if (profile == "control_slow") return 100'000'000;
  return 0;
}

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParticipantOptions {
  int domain_id = 0;
  /// Empty: default_profiles_file().
  std::string profiles_file;
  /// Empty: the file's profile for this role (choose_participant_profile).
  std::string participant_profile;
  /// Participant name shown to other tools (defaults to the node name).
  std::string name = "hx";
  /// A tool or the recorder, which watches every topic: in a lab file's
  /// discovery-server mode it must learn every endpoint (SUPER_CLIENT).
  bool observer = false;
};

/// The profiles file used when none is given: $HX_DDS_PROFILES, else
/// dds/hx_profiles.xml of the configuration directory (hx/core/config_path.h).
std::string default_profiles_file();

/// The participant profiles a Fast DDS XML file defines, in file order.
/// Throws DdsError when the file cannot be read or parsed.
std::vector<std::string> participant_profiles_in(const std::string& file);

/// The participant profile used when none is named: the first that `file`
/// defines of hx_lab_observer (observers only), hx_lab (generated from a lab
/// file: hx deploy profiles) and hx_loopback (config/dds/hx_profiles.xml).
/// Throws DdsError naming the file and what it defines when none is there.
std::string choose_participant_profile(const std::string& file, bool observer);

class Participant {
 public:
  /// Throws DdsError naming the profiles file / profile on failure.
  explicit Participant(const ParticipantOptions& options,
                       eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant& dds() { return *participant_; }
  eprosima::fastdds::dds::Publisher& publisher() { return *publisher_; }
  eprosima::fastdds::dds::Subscriber& subscriber() { return *subscriber_; }
  const ParticipantOptions& options() const { return options_; }

  /// The topic `name` of type `type` (registered on first use). Throws if
  /// the name is already used with another type.
  eprosima::fastdds::dds::Topic& topic(const std::string& name, eprosima::fastdds::dds::TypeSupport type);

  /// Endpoint QoS of a named profile; throws DdsError
  /// "unknown QoS profile 'x' in <file> (known: control_fast, ...)".
  eprosima::fastdds::dds::DataWriterQos writer_qos(const std::string& profile) const;
  eprosima::fastdds::dds::DataReaderQos reader_qos(const std::string& profile) const;

 private:
  ParticipantOptions options_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace hx
