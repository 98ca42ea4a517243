#include "icedem/io/records.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <string_view>

#include "icedem/io/input_error.hpp"

namespace icedem {

namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

double to_double(std::string_view s, const std::string& file, int line) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || end != s.data() + s.size() || !std::isfinite(v)) {
    throw InputError(file, line, "", fmt::format("'{}' is not a finite number", s));
  }
  return v;
}

// Reads the header line; a file cut inside it (no line end) is an error naming the file.
bool read_header(std::istream& in, const std::string& file, std::string& header) {
  if (!std::getline(in, header)) return false;
  if (in.eof()) throw InputError(file, 1, "", "the header is cut short (no line end)");
  return true;
}

// Calls row(cells, line) for every line after the header. Every row is complete: a line with
// another number of values than the header's, an empty line, or a last line without its line
// end (a file cut inside a row) is an error naming the file and line.
template <class Row>
void for_each_row(std::istream& in, const std::string& file, std::size_t columns, Row&& row) {
  std::string line;
  for (int n = 2; std::getline(in, line); ++n) {
    if (in.eof()) throw InputError(file, n, "", "the row is cut short (no line end)");
    if (line.empty()) throw InputError(file, n, "", "an empty line where a row should be");
    const auto cells = split(line);
    if (cells.size() != columns) {
      throw InputError(file, n, "",
                       fmt::format("{} values where the header names {}", cells.size(), columns));
    }
    row(cells, n);
  }
}

}  // namespace

std::string forces_csv_header(const std::vector<std::string>& structure_names,
                              const std::vector<bool>& mounted) {
  std::string head = "time_s";
  for (std::size_t k = 0; k < structure_names.size(); ++k) {
    const std::string& n = structure_names[k];
    head.append(
        fmt::format(",{0}_ice_load_N,{0}_ice_load_mean_N,{0}_ice_load_max_N,{0}_Fx_N,{0}_Fy_N,{0}_"
                    "Fz_N,{0}_Mx_Nm,{0}_My_Nm,"
                    "{0}_Mz_Nm,{0}_contacts",
                    n));
    if (k < mounted.size() && mounted[k]) {
      head.append(
          fmt::format(",{0}_ux_m,{0}_uy_m,{0}_uz_m,{0}_vx_m_per_s,{0}_vy_m_per_s,{0}_vz_m_per_s,"
                      "{0}_ax_m_per_s2,{0}_ay_m_per_s2,{0}_az_m_per_s2",
                      n));
    }
  }
  head.append(",broken_bonds\n");
  return head;
}

std::string forces_csv_row(double time, int time_decimals,
                           const std::vector<StructureLoadSample>& loads, std::size_t broken) {
  std::string row = fmt::format("{:.{}f}", time, time_decimals);
  for (const StructureLoadSample& c : loads) {
    row.append(fmt::format(",{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{}",
                           c.ice_load, c.interval_mean, c.interval_max, c.force.x, c.force.y,
                           c.force.z, c.moment.x, c.moment.y, c.moment.z, c.contacts));
    if (c.mounted) {
      const Vec3 &u = c.displacement, &v = c.velocity, &a = c.acceleration;
      row.append(fmt::format(",{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g}", u.x,
                             u.y, u.z, v.x, v.y, v.z, a.x, a.y, a.z));
    }
  }
  row.append(fmt::format(",{}\n", broken));
  return row;
}

LoadRecord read_load_record(const std::string& forces_csv, const std::string& structure) {
  std::ifstream in(forces_csv);
  if (!in) throw InputError(forces_csv, 0, "", "cannot open the load record");
  std::string header;
  if (!read_header(in, forces_csv, header)) {
    throw InputError(forces_csv, 1, "", "empty: not a forces.csv of icedem");
  }
  const auto names = split(header);
  if (names.empty() || names[0] != "time_s") {
    throw InputError(forces_csv, 1, "", "not a forces.csv of icedem (no time_s column)");
  }
  std::size_t column = 0;
  LoadRecord r;
  r.file = forces_csv;
  const std::string suffix = "_ice_load_N";
  for (std::size_t k = 1; k < names.size(); ++k) {
    const std::string_view n = names[k];
    if (n.size() <= suffix.size() || n.substr(n.size() - suffix.size()) != suffix) continue;
    const std::string name(n.substr(0, n.size() - suffix.size()));
    if (structure.empty() || name == structure) {
      column = k;
      r.structure = name;
      break;
    }
  }
  if (column == 0) {
    throw InputError(forces_csv, 1, "",
                     structure.empty() ? "no structure's ice load in this record"
                                       : fmt::format("no ice load of a structure '{}'", structure));
  }
  // the interval columns follow the instantaneous one (records of earlier versions lack them)
  const bool interval = column + 2 < names.size() &&
                        names[column + 1] == r.structure + "_ice_load_mean_N" &&
                        names[column + 2] == r.structure + "_ice_load_max_N";
  // the rows' times: increasing, at most one output interval (the first gap's) apart; the row
  // of a run's end (also where a resumed run was extended) may come sooner. A quarter of the
  // interval covers the times' rounding (time_decimals resolve a tenth of a step) and finds a
  // repeated, a missing or an out-of-order row.
  double gap = 0.0;
  for_each_row(in, forces_csv, names.size(), [&](const auto& cells, int n) {
    const double t = to_double(cells[0], forces_csv, n);
    if (!r.time.empty()) {
      const double prev = r.time.back(), d = t - prev;
      if (!(d > 0.0)) {
        throw InputError(forces_csv, n, "",
                         fmt::format("time {} s does not follow {} s of the row before: the "
                                     "rows are out of order or repeated",
                                     cells[0], prev));
      }
      if (gap == 0.0) {
        gap = d;
      } else if (d > 1.25 * gap) {
        throw InputError(forces_csv, n, "",
                         fmt::format("time {} s is {:.6g} s after the row before, where the rows "
                                     "are {:.6g} s apart: rows are missing",
                                     cells[0], d, gap));
      }
    }
    r.time.push_back(t);
    r.load.push_back(to_double(cells[column], forces_csv, n));
    if (interval) {
      r.interval_mean.push_back(to_double(cells[column + 1], forces_csv, n));
      r.interval_max.push_back(to_double(cells[column + 2], forces_csv, n));
    }
  });
  return r;
}

const char* const breaks_csv_header =
    "time_s,step,bond,particle_i,particle_j,mode,x_m,y_m,z_m,sigma_Pa,tau_Pa,bending_sigma_Pa\n";

void write_break_rows(std::FILE* f, const std::vector<BondBreak>& breaks, std::size_t from) {
  for (std::size_t k = from; k < breaks.size(); ++k) {
    const BondBreak& b = breaks[k];
    fmt::print(f, "{:.6f},{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", b.time,
               b.step, b.bond, b.particle_i, b.particle_j,
               b.mode == BreakMode::tension ? "tension" : "shear", b.location.x, b.location.y,
               b.location.z, b.sigma, b.tau, b.sigma_bending);
  }
}

BreakRecord read_break_record(const std::string& breaks_csv) {
  std::ifstream in(breaks_csv);
  if (!in) throw InputError(breaks_csv, 0, "", "cannot open the break record");
  std::string header;
  BreakRecord out;
  if (!read_header(in, breaks_csv, header)) return out;  // an empty file: no bond has broken
  const auto names = split(header);
  const auto column = [&](std::string_view name) -> std::ptrdiff_t {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : it - names.begin();
  };
  const std::ptrdiff_t c_time = column("time_s"), c_mode = column("mode"), c_x = column("x_m"),
                       c_y = column("y_m"), c_sigma = column("sigma_Pa"),
                       c_bending = column("bending_sigma_Pa"), c_bond = column("bond");
  if (c_time != 0 || c_mode < 0 || c_x < 0 || c_y < 0 || c_sigma < 0 || c_bond < 0) {
    throw InputError(breaks_csv, 1, "", "not a breaks.csv of icedem");
  }
  out.has_bending = c_bending >= 0;
  for_each_row(in, breaks_csv, names.size(), [&](const auto& cells, int n) {
    const auto num = [&](std::ptrdiff_t c) {
      return to_double(cells[static_cast<std::size_t>(c)], breaks_csv, n);
    };
    const double t = num(c_time);
    if (!out.time.empty() && t < out.time.back()) {
      throw InputError(breaks_csv, n, "",
                       fmt::format("time {} s is before {} s of the row before: the rows are "
                                   "out of order",
                                   cells[static_cast<std::size_t>(c_time)], out.time.back()));
    }
    out.time.push_back(t);
    out.x.push_back(num(c_x));
    out.y.push_back(num(c_y));
    const double bond = num(c_bond);
    if (bond < 0.0 || bond != std::floor(bond) || bond > 4294967295.0) {
      throw InputError(breaks_csv, n, "", fmt::format("bond '{}' is not a bond index", bond));
    }
    out.bond.push_back(static_cast<std::uint32_t>(bond));
    out.tension.push_back(cells[static_cast<std::size_t>(c_mode)] != "shear");
    out.sigma.push_back(num(c_sigma));
    if (out.has_bending) out.bending.push_back(num(c_bending));
  });
  return out;
}

std::vector<std::vector<double>> read_csv_columns(const std::string& csv,
                                                  const std::vector<std::string>& names) {
  std::vector<std::vector<double>> out(names.size());
  std::ifstream in(csv);
  if (!in) return out;
  std::string header;
  if (!read_header(in, csv, header)) return out;
  const auto columns = split(header);
  std::vector<std::size_t> at;
  for (const std::string& name : names) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) {
      throw InputError(csv, 1, "", fmt::format("no column '{}' in the header", name));
    }
    at.push_back(static_cast<std::size_t>(it - columns.begin()));
  }
  for_each_row(in, csv, columns.size(), [&](const auto& cells, int line) {
    for (std::size_t k = 0; k < at.size(); ++k) {
      out[k].push_back(cells[at[k]].empty() ? NAN : to_double(cells[at[k]], csv, line));
    }
  });
  return out;
}

}  // namespace icedem
