#pragma once
/// @file team_timeouts.hpp How long a silent process is given before it counts as gone, by the
/// size of the team. The agents' loops and every process's DDS threads share the host's cores:
/// at 50 agent processes on 2 cores the slowest agent of a healthy lock-step run went 0.87 s
/// unheard, and at 100 the shipped 200 ms liveliness assertions alone were about 50 000
/// datagrams a second (docs/runtime.md, "Many processes"). One rule for every process, so that
/// the world's heartbeat judgement and every reader's liveliness agree.
#include <algorithm>

namespace uavinspect::runtime {

/// [s] max(1 s, 50 ms per agent): the world's heartbeat timeout when none is given, and the
/// least writer liveliness lease of every DDS writer of a team of `agents`.
inline double team_silence_timeout(int agents) { return std::max(1.0, 0.05 * agents); }

/// [s] The least DDS participant lease of a team of `agents`: twice the silence timeout (3 s up
/// to 30 agents with the shipped 3 s; 10 s at 100, which the 100-agent experiments needed).
inline double team_participant_lease(int agents) { return 2.0 * team_silence_timeout(agents); }

}  // namespace uavinspect::runtime
