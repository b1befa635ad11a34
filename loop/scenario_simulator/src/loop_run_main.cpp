// furrow_loop_run: a loop study run locally through furrow's scenarios (no server), for the
// study's datasets and for checking the loop on real simulations.
//   furrow_loop_run DATASET.csv [--effects a,b,..] [--replicates N] [--sensitivity-beds S]
//                   [--seed S] [--fidelity F]
//                   [--default-uncertainty X] [--fit-iterations N] [--bed-cache DIR]
//                   [--threads N] [--json FILE] [--markdown FILE]
//                   [--exclude-rows ID,..] [--run-cache FILE] [--max-effects N]
//                   [--design full|sequential] [--screen-fidelity F] [--screen-beds N]
//                   [--confirm-fidelity F] [--profile-interval]
// --exclude-rows leaves dataset rows out (a point the fidelity cannot run: deeper than its bed,
// or shallower than two of its grains); --run-cache keeps every finished run in FILE and reuses
// it, so a loop stopped by a crash or the end of a session resumes where it stopped.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>

#include "furrow/loop/run_cache.h"
#include "furrow/loop/scenario_simulator.h"

namespace {

int usage(const std::string& why) {
  std::cerr << "furrow_loop_run: " << why
            << "\nusage: furrow_loop_run DATASET.csv [--effects a,b,..] [--replicates N] "
               "[--sensitivity-beds S] [--seed S] [--fidelity F] [--default-uncertainty X] "
               "[--fit-iterations N] [--bed-cache DIR] [--threads N] [--json FILE] "
               "[--markdown FILE] [--exclude-rows ID,..] [--run-cache FILE] [--max-effects N] "
               "[--design full|sequential] [--screen-fidelity F] [--screen-beds N] "
               "[--confirm-fidelity F] [--profile-interval]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace furrow::loop;
  if (argc < 2) return usage("a dataset file is required");
  std::string dataset_path, json_path, md_path, cache_path;
  std::set<std::string> excluded;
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
      } else if (a == "--exclude-rows") {
        std::stringstream ss(value());
        std::string id;
        while (std::getline(ss, id, ',')) excluded.insert(id);
      } else if (a == "--run-cache") {
        cache_path = value();
      } else if (a == "--max-effects") {
        options.max_effects = std::stoi(value());
      } else if (a == "--design") {
        options.design = parse_loop_design(value());
      } else if (a == "--screen-fidelity") {
        options.screen_fidelity = value();
      } else if (a == "--screen-beds") {
        options.screen_beds = std::stoi(value());
      } else if (a == "--confirm-fidelity") {
        options.confirm_fidelity = value();
      } else if (a == "--profile-interval") {
        options.profile_interval = true;
      } else if (!a.empty() && a[0] == '-') {
        return usage("unknown option " + a);
      } else {
        dataset_path = a;
      }
    }
    if (dataset_path.empty()) return usage("a dataset file is required");
    Dataset dataset = read_dataset_file(dataset_path);
    for (const std::string& id : excluded) {
      const auto it = std::find_if(dataset.rows.begin(), dataset.rows.end(),
                                   [&](const DatasetRow& row) { return row.id == id; });
      if (it == dataset.rows.end())
        return usage("--exclude-rows: no row '" + id + "' in " + dataset_path);
      dataset.rows.erase(it);
    }
    LoopPlanner planner(std::move(dataset), options);
    const Simulator scenario = make_scenario_simulator(sim_options);
    RunCache cache(cache_path);
    if (cache.size() > 0) std::cerr << "run cache " << cache_path << ": " << cache.size() << " runs\n";
    int done = 0, reused = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const Simulator logged = [&](const SimRequest& r) {
      const std::string key = run_key(r);
      const Outputs* hit = cache.find(key);
      if (hit) ++reused;
      const Outputs out = hit ? *hit : scenario(r);
      if (!hit) cache.add(key, out);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cerr << "  run " << ++done << " (" << purpose_name(r.purpose) << ", row " << r.row
                << ", " << (r.effect.empty() ? "baseline" : r.effect) << " "
                << (r.effect.empty() ? 0.0 : r.parameter) << ", seed " << r.seed << ", tilt "
                << r.point.tilt_deg << ") at " << s << " s" << (hit ? " (from the run cache)" : "")
                << ":";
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
    std::cerr << "runs: " << done << ", of which " << reused << " from the run cache\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "furrow_loop_run: " << e.what() << "\n";
    return 1;
  }
}
