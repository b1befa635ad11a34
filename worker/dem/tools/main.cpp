// furrow-dem: run a scene file (docs/scene-format.md).
//   furrow-dem run scene.yaml [--output DIR]
//   furrow-dem check scene.yaml          (parse and validate only)
#include <exception>
#include <iostream>
#include <string>

#include "runner.h"
#include "scene.h"

namespace {
int usage() {
  std::cerr << "usage: furrow-dem run SCENE.yaml [--output DIR]\n"
               "       furrow-dem check SCENE.yaml\n";
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage();
  const std::string cmd = argv[1], path = argv[2];
  std::string output;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--output" && i + 1 < argc) {
      output = argv[++i];
    } else {
      std::cerr << "furrow-dem: unknown argument '" << a << "'\n";
      return usage();
    }
  }
  if (cmd != "run" && cmd != "check") return usage();
  try {
    furrow::dem::scene::Scene scene = furrow::dem::scene::load_scene(path);
    if (!output.empty()) scene.output_dir = output;
    if (cmd == "check") {
      std::cout << path << ": ok (" << scene.particles.size() << " particles, "
                << scene.walls.size() << " walls)\n";
      return 0;
    }
    furrow::dem::scene::run_scene(scene, std::cout);
  } catch (const std::exception& e) {
    std::cerr << "furrow-dem: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
