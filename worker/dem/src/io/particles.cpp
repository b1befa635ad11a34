#include "furrow/dem/io/particles.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace furrow::dem::io {

void ParticleData::validate() const {
  const std::size_t n = position.size();
  auto check = [n](std::size_t got, const char* what) {
    if (got != 0 && got != n)
      throw std::invalid_argument(std::string("particle array '") + what + "' has " +
                                  std::to_string(got) + " entries; expected 0 or " +
                                  std::to_string(n) + " (one per particle)");
  };
  if (radius.size() != n)
    throw std::invalid_argument("particle array 'radius' has " + std::to_string(radius.size()) +
                                " entries; expected " + std::to_string(n));
  check(velocity.size(), "velocity");
  check(spin.size(), "spin");
  check(id.size(), "id");
  check(displacement.size(), "displacement");
  check(density.size(), "density");
  check(type.size(), "type");
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open file " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write file " + path);
  out << text;
  if (!out) throw std::runtime_error("error writing file " + path);
}

}  // namespace furrow::dem::io
