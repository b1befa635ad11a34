// furrow_loop_run: a loop study run locally through furrow's scenarios (no server), for the
// study's datasets and for checking the loop on real simulations.
//   furrow_loop_run DATASET.csv [--effects a,b,..] [--replicates N] [--sensitivity-beds S]
//                   [--seed S] [--fidelity F]
//                   [--default-uncertainty X] [--fit-iterations N] [--bed-cache DIR]
//                   [--threads N] [--json FILE] [--markdown FILE]
#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "furrow/loop/scenario_simulator.h"

namespace {

int usage(const std::string& why) {
  std::cerr << "furrow_loop_run: " << why
            << "\nusage: furrow_loop_run DATASET.csv [--effects a,b,..] [--replicates N] "
               "[--sensitivity-beds S] [--seed S] [--fidelity F] [--default-uncertainty X] "
               "[--fit-iterations N] [--bed-cache DIR] [--threads N] [--json FILE] "
               "[--markdown FILE]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace furrow::loop;
  if (argc < 2) return usage("a dataset file is required");
  std::string dataset_path, json_path, md_path;
  LoopOptions options;
  ScenarioSimulatorOptions sim_options;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--effects") {
        std::stringstream ss(value());
        std::string name;
        while (std::getline(ss, name, ',')) options.effects.push_back(name);
      } else if (a == "--replicates") {
        options.replicates = std::stoi(value());
      } else if (a == "--sensitivity-beds") {
        options.sensitivity_seeds = std::stoi(value());
      } else if (a == "--seed") {
        options.base_seed = std::stoull(value());
      } else if (a == "--fidelity") {
        options.fidelity = value();
      } else if (a == "--default-uncertainty") {
        options.default_relative_uncertainty = std::stod(value());
      } else if (a == "--fit-iterations") {
        options.max_fit_iterations = std::stoi(value());
      } else if (a == "--bed-cache") {
        sim_options.run.bed_cache_dir = value();
      } else if (a == "--threads") {
        sim_options.run.threads = std::stoi(value());
      } else if (a == "--json") {
        json_path = value();
      } else if (a == "--markdown") {
        md_path = value();
      } else if (!a.empty() && a[0] == '-') {
        return usage("unknown option " + a);
      } else {
        dataset_path = a;
      }
    }
    if (dataset_path.empty()) return usage("a dataset file is required");
    LoopPlanner planner(read_dataset_file(dataset_path), options);
    const Simulator scenario = make_scenario_simulator(sim_options);
    int done = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const Simulator logged = [&](const SimRequest& r) {
      const Outputs out = scenario(r);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cerr << "  run " << ++done << " (" << purpose_name(r.purpose) << ", row " << r.row
                << ", " << (r.effect.empty() ? "baseline" : r.effect) << " "
                << (r.effect.empty() ? 0.0 : r.parameter) << ", seed " << r.seed << ", tilt "
                << r.point.tilt_deg << ") at " << s << " s:";
      // Every output, so a study stopped early still leaves its evidence in the log.
      for (std::size_t k = 0; k < kOutputCount; ++k)
        if (out.values[k])
          std::cerr << " " << output_name(static_cast<Output>(k)) << " " << *out.values[k];
      std::cerr << "\n";
      return out;
    };
    const LoopReport report =
        run_loop(planner, logged, [](const std::string& stage, std::size_t n) {
          std::cerr << "loop stage " << stage << ": " << n << " simulations\n";
        });
    if (!json_path.empty()) std::ofstream(json_path) << to_json(report) << "\n";
    if (!md_path.empty()) std::ofstream(md_path) << to_markdown(report);
    std::cout << report.summary << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "furrow_loop_run: " << e.what() << "\n";
    return 1;
  }
}
