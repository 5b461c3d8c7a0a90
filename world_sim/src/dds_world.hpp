#pragma once
/// @file dds_world.hpp The world simulator process's DDS adapter: waits for the agents, runs the
/// clock (lock-step or real time), moves states out and commands in, declares silent agents
/// dead, publishes clock and mission status, and writes the results directory at the end.
#include <atomic>
#include <filesystem>
#include <memory>
#include <string>

#include "uavinspect/dds/participant.hpp"
#include "uavinspect/dds/process.hpp"
#include "uavinspect/world_core/world_core.hpp"

namespace uavinspect::worldsim {

struct WorldAppOptions {
  std::string config_file;
  int agents = 0;                       ///< > 0 overrides uavs.count
  runtime::TransportOptions transport;
  std::filesystem::path out_dir = "results/run";
  WorldOptions world;
  double rate = 1.0;                    ///< real time: simulated seconds per wall second
  double step_timeout = 10.0;           ///< [s] wall: lock-step wait for one step's commands
  double startup_timeout = 60.0;        ///< [s] wall: waiting for the agents to be ready
  double status_period = 0.1;           ///< [s] wall: status and clock publication period
};

enum ExitCode : int {
  kExitComplete = 0,     ///< every target inspected
  kExitInternal = 1,
  kExitInput = 2,
  kExitIncomplete = 3,   ///< time limit, stall or divergence before 100 %
  kExitNoAgents = 4,     ///< no agent became ready, or all died
};

class WorldApp {
 public:
  explicit WorldApp(WorldAppOptions options);
  ~WorldApp();
  int run();
  void stop();

 private:
  struct Dds;
  int run_checked();
  void pump();
  void publish_states();
  void publish_status(runtime::Phase phase, const std::string& message, bool force);
  void process_losses();
  /// Writes a sample through runtime::write_sample (retried while refused, for half the step
  /// timeout); a sample still refused is counted as lost.
  void put(eprosima::fastdds::dds::DataWriter* w, void* sample, const char* what);

  WorldAppOptions opt_;
  std::shared_ptr<const Scenario> world_;
  std::unique_ptr<WorldCore> core_;
  runtime::Wakeup wake_;
  std::unique_ptr<Dds> dds_;
  std::atomic<bool> stop_{false};
  std::int64_t write_refusals_ = 0;  ///< writes Fast DDS refused and that were retried
  std::int64_t lost_writes_ = 0;     ///< writes still refused after the retry time
};

}  // namespace uavinspect::worldsim
