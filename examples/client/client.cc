// A third-party client of an hx lab: subscribes to the device states (the
// glove's hx/glove/{glove}/state and the platform's hx/cable/{platform}/state)
// through hx::core's typed readers and prints, once a second, each one's
// publish rate (from the samples' header.seq: the device's loop rate) and the
// rate this client took samples at (the profiles keep the last sample only,
// so a 1 kHz state polled every 10 ms is taken at about 100 Hz).
//
//   hx_client_example [--domain N] [--seconds S] [--glove NAME] [--platform NAME]
//
// Exits 0 when both states arrived during the run, 1 when one never did, 2 on
// a bad argument. Built out of tree against an installed hx-dev
// (CMakeLists.txt: find_package(hx) and hx::core); the DDS profiles are the
// installed ones (hx/core/config_path.h), or $HX_DDS_PROFILES.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>

#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"

namespace {

struct Options {
  int domain = 0;
  double seconds = 5.0;
  hx::DeviceNames devices;
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--domain") o.domain = std::stoi(value);
    else if (flag == "--seconds") o.seconds = std::stod(value);
    else if (flag == "--glove") o.devices.glove = value;
    else if (flag == "--platform") o.devices.platform = value;
    else return false;
  }
  return argc % 2 == 1;
}

/// A typed reader of one topic and the samples it took.
template <class Spec>
struct Counted {
  Counted(hx::Participant& participant, const Spec& spec, const hx::DeviceNames& devices)
      : name(spec.of(devices)), reader(participant, name, std::string(spec.qos_profile)) {}
  void take() {
    while (reader.take_next(sample)) ++total;
  }
  std::string name;
  hx::Reader<typename Spec::PubSubType> reader;
  typename Spec::Data sample;
  uint64_t total = 0, total_at_print = 0, seq_at_print = 0;
};

template <class C>
void print_rate(C& c, double seconds) {
  const uint64_t seq = c.total > 0 ? c.sample.header().seq() : 0;
  const uint64_t published = c.seq_at_print > 0 && seq >= c.seq_at_print ? seq - c.seq_at_print : 0;  // a restarted writer starts again at 1
  std::printf("  %-24s published %7.1f Hz, taken %7.1f Hz  (%llu samples, %d writers)\n", c.name.c_str(),
              static_cast<double>(published) / seconds, static_cast<double>(c.total - c.total_at_print) / seconds,
              static_cast<unsigned long long>(c.total), c.reader.matched_writers());
  c.total_at_print = c.total;
  c.seq_at_print = seq;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) {
    std::cerr << "usage: hx_client_example [--domain N] [--seconds S] [--glove NAME] [--platform NAME]\n";
    return 2;
  }
  hx::ParticipantOptions participant_options;
  participant_options.domain_id = o.domain;
  participant_options.name = "hx_client_example";
  hx::Participant participant(participant_options);
  Counted glove(participant, hx::topics::kGloveState, o.devices);
  Counted cable(participant, hx::topics::kCableState, o.devices);

  using clock = std::chrono::steady_clock;
  const clock::time_point end = clock::now() + std::chrono::duration_cast<clock::duration>(
                                                   std::chrono::duration<double>(o.seconds));
  clock::time_point last_print = clock::now();
  while (clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    glove.take();
    cable.take();
    const double since_print = std::chrono::duration<double>(clock::now() - last_print).count();
    if (since_print >= 1.0) {
      std::printf("domain %d, last %.1f s:\n", o.domain, since_print);
      print_rate(glove, since_print);
      print_rate(cable, since_print);
      std::fflush(stdout);
      last_print = clock::now();
    }
  }
  std::printf("received: %s %llu, %s %llu\n", glove.name.c_str(), static_cast<unsigned long long>(glove.total),
              cable.name.c_str(), static_cast<unsigned long long>(cable.total));
  return glove.total > 0 && cable.total > 0 ? 0 : 1;
}
