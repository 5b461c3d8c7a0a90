# benchmarks: added with bench/bench_agent_step.cpp
