// Dataset CSV reader (format: docs/datasets.md). Long format, one measured output per line;
// lines sharing a row_id form one row and must agree on the operating point.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "furrow/loop/dataset.h"

namespace furrow::loop {
namespace {

const std::vector<std::string> kRequired = {"row_id",  "tool",      "gang_deg", "tilt_deg",
                                            "depth_m", "speed_m_s", "output",   "value"};
const std::vector<std::string> kOptional = {"soil", "sd", "se", "count", "note"};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// Split one CSV line; double quotes protect commas ("" is a literal quote).
std::vector<std::string> split_csv(const std::string& line, bool& ok) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  ok = true;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (quoted) ok = false;
  out.push_back(trim(cur));
  return out;
}

struct Cursor {
  const std::string& source;
  int line;
  const std::vector<std::string>& header;
  const std::vector<std::string>& fields;

  [[noreturn]] void fail(const std::string& column, const std::string& what) const {
    throw DatasetError(source, line, column, what);
  }
  std::optional<std::string> get(const std::string& column) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == column) {
        if (fields[i].empty()) return std::nullopt;
        return fields[i];
      }
    }
    return std::nullopt;
  }
  double number(const std::string& column, const std::string& text, double lo, double hi,
                const std::string& unit) const {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != text.size() || !std::isfinite(v)) fail(column, "'" + text + "' is not a number");
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << "value " << text << " is outside the allowed range [" << lo << ", " << hi << "] "
         << unit;
      fail(column, os.str());
    }
    return v;
  }
  std::vector<double> list(const std::string& column, double lo, double hi,
                           const std::string& unit) const {
    const auto text = get(column);
    if (!text) fail(column, "is required");
    std::vector<double> values;
    std::stringstream ss(*text);
    std::string item;
    while (std::getline(ss, item, ';')) values.push_back(number(column, trim(item), lo, hi, unit));
    if (values.empty()) fail(column, "is required");
    return values;
  }
};

}  // namespace

DatasetError::DatasetError(std::string source, int line, std::string column,
                           const std::string& what)
    : std::runtime_error(source + ":" + std::to_string(line) +
                         (column.empty() ? "" : ": column '" + column + "'") + ": " + what),
      source_(std::move(source)),
      line_(line),
      column_(std::move(column)) {}

std::size_t Dataset::observation_count() const {
  std::size_t n = 0;
  for (const auto& r : rows)
    for (const auto& m : r.measured) n += m.has_value();
  return n;
}

std::optional<double> measurement_uncertainty(const Measurement& m) {
  if (m.standard_error) return *m.standard_error;
  if (m.sd && m.count) return *m.sd / std::sqrt(static_cast<double>(*m.count));
  if (m.sd) return *m.sd;
  return std::nullopt;
}

Dataset read_dataset_csv(std::istream& in, const std::string& source, const std::string& name) {
  Dataset ds;
  ds.name = name;
  std::vector<std::string> header;
  std::map<std::string, std::size_t> row_index;
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const std::string text = trim(raw);
    if (text.empty()) continue;
    if (text[0] == '#') {
      ds.comments.push_back(trim(text.substr(1)));
      continue;
    }
    bool ok = true;
    auto fields = split_csv(text, ok);
    if (!ok) throw DatasetError(source, line, "", "unterminated double quote");
    if (header.empty()) {
      header = fields;
      for (std::size_t i = 0; i < header.size(); ++i) {
        const auto& h = header[i];
        const bool known = std::find(kRequired.begin(), kRequired.end(), h) != kRequired.end() ||
                           std::find(kOptional.begin(), kOptional.end(), h) != kOptional.end();
        if (!known)
          throw DatasetError(source, line, h,
                             "unknown column (column " + std::to_string(i + 1) + "); required: " +
                                 join(kRequired) + "; optional: " + join(kOptional));
        for (std::size_t j = 0; j < i; ++j)
          if (header[j] == h) throw DatasetError(source, line, h, "duplicate column");
      }
      for (const auto& r : kRequired)
        if (std::find(header.begin(), header.end(), r) == header.end())
          throw DatasetError(source, line, r, "required column missing from the header");
      continue;
    }
    if (fields.size() != header.size())
      throw DatasetError(source, line, "",
                         "has " + std::to_string(fields.size()) + " fields, the header has " +
                             std::to_string(header.size()));
    const Cursor c{source, line, header, fields};
    const auto id = c.get("row_id");
    if (!id) c.fail("row_id", "is required");
    const auto tool = c.get("tool");
    if (!tool) c.fail("tool", "is required");
    const auto gang = c.list("gang_deg", -90, 90, "deg");
    const auto tilt = c.list("tilt_deg", -90, 90, "deg");
    const auto depth = c.list("depth_m", 0, 1, "m");
    const auto speed = c.list("speed_m_s", 0, 20, "m/s");
    std::size_t n = 1;
    for (const auto* v : {&gang, &tilt, &depth, &speed}) {
      if (v->size() == 1) continue;
      if (n != 1 && v->size() != n)
        c.fail("", "';' lists of operating variables must all have the same length");
      n = v->size();
    }
    std::vector<PointSpec> points(n);
    for (std::size_t k = 0; k < n; ++k) {
      auto& p = points[k];
      p.tool = *tool;
      p.soil = c.get("soil").value_or("");
      p.gang_deg = gang.size() == 1 ? gang[0] : gang[k];
      p.tilt_deg = tilt.size() == 1 ? tilt[0] : tilt[k];
      p.depth_m = depth.size() == 1 ? depth[0] : depth[k];
      p.speed_m_s = speed.size() == 1 ? speed[0] : speed[k];
    }
    const auto out_name = c.get("output");
    if (!out_name) c.fail("output", "is required; valid outputs: " + output_names_joined());
    Output output{};
    try {
      output = output_from_name(*out_name);
    } catch (const std::invalid_argument& e) {
      c.fail("output", e.what());
    }
    Measurement m;
    const auto value = c.get("value");
    if (!value) c.fail("value", "is required");
    m.value = c.number("value", *value, -1e12, 1e12, "(output unit)");
    if (auto s = c.get("sd")) m.sd = c.number("sd", *s, 0, 1e12, "(output unit)");
    if (auto s = c.get("se")) m.standard_error = c.number("se", *s, 0, 1e12, "(output unit)");
    if (auto s = c.get("count")) {
      const double v = c.number("count", *s, 1, 1e9, "");
      if (v != std::floor(v)) c.fail("count", "'" + *s + "' is not a whole number");
      m.count = static_cast<int>(v);
    }
    m.note = c.get("note").value_or("");
    if (auto u = measurement_uncertainty(m); u && *u == 0)
      c.fail("se",
             "a zero uncertainty cannot weight a residual; leave sd and se empty to use "
             "the default relative uncertainty");

    auto it = row_index.find(*id);
    if (it == row_index.end()) {
      DatasetRow row;
      row.id = *id;
      row.points = points;
      row.line = line;
      it = row_index.emplace(*id, ds.rows.size()).first;
      ds.rows.push_back(std::move(row));
    }
    auto& row = ds.rows[it->second];
    const auto& p0 = row.points;
    bool same = p0.size() == points.size();
    for (std::size_t k = 0; same && k < points.size(); ++k)
      same = p0[k].tool == points[k].tool && p0[k].soil == points[k].soil &&
             p0[k].gang_deg == points[k].gang_deg && p0[k].tilt_deg == points[k].tilt_deg &&
             p0[k].depth_m == points[k].depth_m && p0[k].speed_m_s == points[k].speed_m_s;
    if (!same)
      c.fail("row_id", "row '" + *id + "' was given a different operating point on line " +
                           std::to_string(row.line));
    auto& slot = row.measured[static_cast<std::size_t>(output)];
    if (slot) c.fail("output", "row '" + *id + "' already has a value for " + *out_name);
    slot = m;
  }
  if (header.empty()) throw DatasetError(source, line, "", "no header line");
  if (ds.rows.empty()) throw DatasetError(source, line, "", "no data lines");
  return ds;
}

Dataset read_dataset_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw DatasetError(path, 0, "", "cannot open the file");
  std::string name = path;
  if (auto s = name.find_last_of('/'); s != std::string::npos) name = name.substr(s + 1);
  if (auto d = name.rfind(".csv"); d != std::string::npos) name = name.substr(0, d);
  return read_dataset_csv(in, path, name);
}

}  // namespace furrow::loop
