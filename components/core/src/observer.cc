#include "hx/core/observer.h"

#include <pthread.h>
#include <sched.h>
#include <spdlog/spdlog.h>

#include "hx/core/clock.h"

namespace hx {

namespace {

int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  return int64_t{t.seconds()} * 1'000'000'000 + t.nanosec();
}

}  // namespace

ObservedReader::ObservedReader(uint32_t id_, Participant& participant, const std::string& topic_,
                               const std::string& type_, bool reliable_, bool transient_local_, Wakeup& wakeup,
                               int keep_last_depth)
    : id(id_),
      topic(topic_),
      type(type_),
      reliable(reliable_),
      transient_local(transient_local_),
      reader(participant, topic_, type_, reliable_, transient_local_, &wakeup, keep_last_depth) {}

namespace {

/// Runs `make` with the calling thread at SCHED_FIFO `priority` (when
/// permitted), then puts the thread's scheduling back: the threads that
/// `make` starts inherit the priority, the caller keeps its own.
template <typename Make>
auto with_inherited_priority(int priority, Make make) {
  int policy = SCHED_OTHER;
  sched_param previous{};
  const bool raised = priority > 0 && pthread_getschedparam(pthread_self(), &policy, &previous) == 0 && [&] {
    sched_param param{};
    param.sched_priority = priority;
    return pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
  }();
  if (priority > 0 && !raised)
    spdlog::warn("observer: SCHED_FIFO {} for the receive threads not permitted; normal scheduling", priority);
  struct Restore {
    bool raised;
    int policy;
    sched_param previous;
    ~Restore() {
      if (raised) pthread_setschedparam(pthread_self(), policy, &previous);
    }
  } restore{raised, policy, previous};
  return make();
}

}  // namespace

Observer::Observer(const DomainOptions& domain, const std::string& name, int keep_last_depth, int receive_priority)
    : keep_last_depth_(keep_last_depth),
      participant_(with_inherited_priority(receive_priority, [&] {
        return std::make_unique<Participant>(participant_options(domain, name, ParticipantRole::kObserver), &monitor_);
      })),
      own_prefix_(guid_to_string(participant_->dds().guid()).substr(0, 24)) {}

Observer::~Observer() {
  readers_.clear();
  participant_.reset();
}

std::vector<EndpointInfo> Observer::writer_events() {
  std::vector<EndpointInfo> events = monitor_.drain();
  std::vector<EndpointInfo> writers;
  writers.reserve(events.size());
  for (EndpointInfo& e : events)
    if (e.is_writer && e.participant_guid_prefix != own_prefix_) writers.push_back(std::move(e));
  return writers;
}

const ObservedReader& Observer::open(const std::string& topic, const std::string& type, bool reliable,
                                     bool transient_local) {
  for (const auto& r : readers_)
    if (r->topic == topic && r->reliable == reliable && r->transient_local == transient_local) return *r;
  readers_.push_back(std::make_unique<ObservedReader>(next_id_, *participant_, topic, type, reliable, transient_local,
                                                      wakeup_, keep_last_depth_));
  ++next_id_;
  return *readers_.back();
}

void Observer::close(const std::string& topic) {
  for (auto it = readers_.begin(); it != readers_.end();)
    it = (*it)->topic == topic ? readers_.erase(it) : it + 1;
}

bool Observer::take(const SampleHandler& on_sample) {
  for (std::size_t i = 0; i < readers_.size(); ++i) {  // by index: on_sample may open readers
    ObservedReader& r = *readers_[i];  // stays where it is when more are opened
    while (r.reader.take_next(sample_, info_)) {
      int64_t receive_ns = to_ns(info_.reception_timestamp);
      if (receive_ns <= 0) receive_ns = realtime_ns();
      const ObservedSample s{sample_, info_.sample_identity.writer_guid(), receive_ns, to_ns(info_.source_timestamp)};
      if (!on_sample(r, s)) return false;
    }
  }
  return true;
}

uint64_t Observer::samples_lost() const {
  uint64_t lost = 0;
  for (const auto& r : readers_) lost += r->reader.samples_lost();
  return lost;
}

}  // namespace hx
