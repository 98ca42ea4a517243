#include "icedem/scenario/scenario.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "icedem/calibration/strength_fit.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/scenario/reader.hpp"

namespace icedem {

using namespace scenario_detail;  // NOLINT: the reader's vocabulary

namespace {

constexpr double max_particles = 5e7;  // about 30 GB of state with its bonds and pairs

// Normalises a direction, except one that already is a unit vector to rounding (so that the
// resolved file reads back to the same bits).
Vec3 unit(const Vec3& v) {
  const double len = norm(v);
  return std::fabs(len - 1.0) <= 4e-16 ? v : v / len;
}

// Structure names become table names and CSV column prefixes.
bool valid_name(const std::string& name) {
  return !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

// A file named in the scenario: a relative path is relative to the scenario file's folder.
std::string beside_scenario(const Reader& r, const std::string& file) {
  if (std::filesystem::path(file).is_absolute()) return file;
  return (std::filesystem::path(r.file()).parent_path() / file).lexically_normal().string();
}

// ---------------------------------------------------------------------------------------------
// sections

// A bending specimen's length defaults to span + thickness (set by read_bending).
void read_ice(Reader& r, IceScenario& ice, bool bending) {
  ice.length = r.number("ice.length", Dim::length, bending ? std::optional(0.0) : std::nullopt,
                        bending ? non_negative : positive);
  ice.width = r.number("ice.width", Dim::length, std::nullopt, positive);
  ice.thickness = r.number("ice.thickness", Dim::length, std::nullopt, positive);
  ice.particle_diameter = r.number("ice.particle_diameter", Dim::length, std::nullopt, positive);
  if (ice.particle_diameter > ice.thickness * 1.5) {
    throw r.error("ice.particle_diameter",
                  fmt::format("{} m is larger than 1.5 x the ice thickness {} m: one layer of "
                              "particles cannot represent the sheet",
                              ice.particle_diameter, ice.thickness));
  }
  if (ice.particle_diameter > (ice.length > 0.0 ? std::min(ice.length, ice.width) : ice.width)) {
    throw r.error("ice.particle_diameter", "larger than the sheet");
  }
  // the generator's lattice: refuse sheets that cannot be held in memory before building them
  const double d = ice.particle_diameter;
  // (a bending specimen's default length, span + thickness, is known only later: 20 h bounds it)
  const double length = ice.length > 0.0 ? ice.length : 20.0 * ice.thickness;
  const double particles = std::floor(length / d) *
                           std::floor(ice.width / (0.5 * std::sqrt(3.0) * d)) *
                           std::max(1.0, std::round(ice.thickness / d));
  if (!(particles <= max_particles)) {
    throw r.error("ice.particle_diameter",
                  fmt::format("the sheet would hold about {:.3g} particles, more than the {:.3g} "
                              "this version can run: use a larger diameter or a smaller sheet",
                              particles, max_particles));
  }
  ice.density = r.number("ice.density", Dim::density, 920.0, positive);
  ice.packing = r.choice("ice.packing", Packing::square, packing_names);
  ice.size_dispersion = r.number("ice.size_dispersion", Dim::none, 0.0, half_open(0.0, 0.5));
  ice.position_jitter = r.number("ice.position_jitter", Dim::none, 0.0, half_open(0.0, 0.25));
  if (!bending) {
    ice.flexural_strength = r.optional_number("ice.flexural_strength", Dim::pressure, positive);
    ice.calibration = r.string("ice.calibration", "");
    if (!ice.calibration.empty() && !ice.flexural_strength) {
      throw r.error("ice.calibration",
                    "a calibration fit is used only to derive the bond strength from "
                    "ice.flexural_strength, which is not given");
    }
    if (!ice.calibration.empty()) ice.calibration = beside_scenario(r, ice.calibration);
  }
}

void read_bending(Reader& r, Scenario& s) {
  BendingScenario& b = s.bending;
  const double h = s.ice.thickness;
  b.span = r.number("bending.span", Dim::length, 6.0 * h, positive);
  if (s.ice.length == 0.0) s.ice.length = b.span + h;
  if (!(b.span + s.ice.particle_diameter <= s.ice.length * (1.0 + 1e-12))) {
    throw r.error("bending.span", fmt::format("{} m leaves no particle over the supports of a "
                                              "{} m specimen (ice.length)",
                                              b.span, s.ice.length));
  }
  b.support_diameter = r.number("bending.support_diameter", Dim::length, h, positive);
  b.platen_diameter = r.number("bending.platen_diameter", Dim::length, h, positive);
  r.known().insert("bending.platen_speed");
  if (const toml::node* n = r.find("bending.platen_speed");
      n != nullptr && n->value_exact<std::string>() && *n->value_exact<std::string>() == "auto") {
    b.platen_speed = 0.0;
  } else if (n != nullptr) {
    b.platen_speed = r.number("bending.platen_speed", Dim::velocity, std::nullopt, positive);
  }
  b.quasi_static_periods =
      r.number("bending.quasi_static_periods", Dim::none, 20.0, closed(1.0, 1e4));
  b.stop_fraction = r.number("bending.stop_fraction", Dim::none, 0.3, {Range::open_open, 0.0, 1.0});
  b.max_deflection = r.number("bending.max_deflection", Dim::length, 0.0, non_negative);
}

void read_contact(Reader& r, const std::string& s, ContactScenario& c, const ContactScenario& def) {
  c.normal_stiffness =
      r.number(s + ".normal_stiffness", Dim::stiffness, def.normal_stiffness, positive);
  c.shear_stiffness =
      r.number(s + ".shear_stiffness", Dim::stiffness, def.shear_stiffness, non_negative);
  c.friction = r.number(s + ".friction", Dim::none, def.friction, closed(0.0, 10.0));
  c.restitution = r.number(s + ".restitution", Dim::none, def.restitution, open_closed(0.0, 1.0));
}

// Eq. 6 of the paper with the tool's own fit (or the one in ice.calibration): the bond strength
// that gives the ice's flexural strength at the sheet's D / h.
BondDerivation derive_bond_strength(Reader& r, const Scenario& s, double& strength) {
  for (const char* key : {"bond.strength", "bond.tensile_strength", "bond.shear_strength"}) {
    if (r.has(key)) {
      throw r.error(key,
                    "give either ice.flexural_strength (the bond strength is then derived "
                    "from it) or the bond strength, not both");
    }
  }
  StrengthFit fit;
  try {
    fit = s.ice.calibration.empty() ? builtin_strength_fit() : read_strength_fit(s.ice.calibration);
  } catch (const std::runtime_error& e) {
    throw r.error("ice.calibration", e.what());
  }
  BondDerivation d;
  d.flexural_strength = *s.ice.flexural_strength;
  d.diameter_ratio = s.ice.particle_diameter / s.ice.thickness;
  if (d.diameter_ratio < fit.min_ratio * (1.0 - 1e-9) ||
      d.diameter_ratio > fit.max_ratio * (1.0 + 1e-9)) {
    throw r.error("ice.flexural_strength",
                  fmt::format("D / h = {:.4g} is outside the range of the calibration fit's "
                              "bending tests, {:.4g} to {:.4g} ({})",
                              d.diameter_ratio, fit.min_ratio, fit.max_ratio, fit.source));
  }
  // a fit is made for one lattice: its packing must be the sheet's
  const std::string packing = name_of(s.ice.packing, packing_names);
  if (!fit.settings.empty() && fit.settings.rfind(packing + " packing", 0) != 0) {
    throw r.error("ice.flexural_strength",
                  fmt::format("the calibration fit ({}) was made for other settings ({}); this "
                              "sheet has {} packing: run `icedem calibrate sweep --set "
                              "ice.packing={}` and give its fit.json as ice.calibration",
                              fit.source, fit.settings, packing, packing));
  }
  d.fitted_strength = fit.at(d.diameter_ratio);
  d.reference_bond_strength = fit.reference_bond_strength;
  d.fit = fmt::format("{} (a = {:.6g} Pa, b = {:.6g}, c = {:.6g} Pa{})", fit.source, fit.a, fit.b,
                      fit.c, fit.settings.empty() ? "" : "; " + fit.settings);
  strength = fit.bond_strength(d.flexural_strength, d.diameter_ratio);
  if (!(strength > 0.0) || !std::isfinite(strength)) {
    throw r.error("ice.flexural_strength",
                  fmt::format("the calibration fit ({}) gives sigma_f = {} Pa at D / h = {}: no "
                              "bond strength follows",
                              fit.source, d.fitted_strength, d.diameter_ratio));
  }
  return d;
}

void read_bond(Reader& r, const Scenario& s, BondScenario& b) {
  std::optional<double> strength = r.optional_number("bond.strength", Dim::pressure, positive);
  if (s.ice.flexural_strength) {
    double derived = 0.0;
    b.derived = derive_bond_strength(r, s, derived);
    strength = derived;
  }
  if (!strength && !(r.has("bond.tensile_strength") && r.has("bond.shear_strength"))) {
    throw r.error("bond.strength", "missing required value (a stress in Pa, kPa, MPa, GPa)");
  }
  b.tensile_strength = r.number("bond.tensile_strength", Dim::pressure, strength, positive);
  b.shear_strength = r.number("bond.shear_strength", Dim::pressure, strength, positive);
  b.normal_stiffness =
      r.number("bond.normal_stiffness", Dim::stiffness, s.contact.normal_stiffness, positive);
  b.shear_stiffness =
      r.number("bond.shear_stiffness", Dim::stiffness, s.contact.shear_stiffness, non_negative);
  b.radius_multiplier = r.number("bond.radius_multiplier", Dim::none, 1.0, open_closed(0.0, 1.0));
  b.damping_ratio = r.number("bond.damping_ratio", Dim::none, 0.2, closed(0.0, 1.0));
  b.gap_tolerance = r.number("bond.gap_tolerance", Dim::length, 1e-6 * s.ice.particle_diameter,
                             closed(0.0, 0.5 * s.ice.particle_diameter));
}

void read_water(Reader& r, WaterScenario& w) {
  w.enabled = r.boolean("water.enabled", true);
  w.density = r.number("water.density", Dim::density, 1000.0, positive);
  w.level = r.number("water.level", Dim::length, 0.0);
  w.drag = r.number("water.drag", Dim::none, 0.4, non_negative);
  w.rotational_drag = r.number("water.rotational_drag", Dim::none, 0.01, non_negative);
  w.added_mass = r.number("water.added_mass", Dim::none, 0.0, closed(0.0, 10.0));
  w.current = r.vector3("water.current", Dim::velocity, Vec3{});
}

void read_structure(Reader& r, const Scenario& s, const std::string& p, const std::string& name,
                    StructureScenario& st) {
  st.key_prefix = p;
  st.kind = r.choice(p + ".kind", StructureKind::cone, kind_names);
  st.name = r.string(p + ".name", name.empty() ? name_of(st.kind, kind_names) : name);
  if (!valid_name(st.name)) {
    throw r.error(p + ".name", fmt::format("'{}': a structure name is 1 to 64 letters, digits, "
                                           "'_' or '-'",
                                           st.name));
  }
  st.velocity = r.number(p + ".velocity", Dim::velocity, 0.0);
  st.direction = r.vector3(p + ".direction", Dim::none, Vec3{1.0, 0.0, 0.0});
  const double len = norm(st.direction);
  if (!(len > 0.0)) throw r.error(p + ".direction", "must not be the zero vector");
  st.direction = unit(st.direction);
  const double level = s.water.level, h = s.ice.thickness, d = s.ice.particle_diameter;
  switch (st.kind) {
    case StructureKind::cone: {
      st.waterline_diameter =
          r.number(p + ".waterline_diameter", Dim::length, std::nullopt, positive);
      st.cone_angle_deg = r.number(p + ".cone_angle_deg", Dim::angle, 60.0, closed(1.0, 89.0));
      st.top_diameter = r.number(p + ".top_diameter", Dim::length, std::nullopt, positive);
      if (!(st.top_diameter < st.waterline_diameter)) {
        throw r.error(p + ".top_diameter",
                      fmt::format("{} m must be smaller than the waterline diameter {} m",
                                  st.top_diameter, st.waterline_diameter));
      }
      const double tan_a = std::tan(st.cone_angle_deg * std::acos(-1.0) / 180.0);
      const double rise = 0.5 * (st.waterline_diameter - st.top_diameter) * tan_a;
      st.height = r.number(p + ".height", Dim::length, rise + 5.0 * h, positive);
      const double reach = 0.5 * st.waterline_diameter + h / tan_a + 0.5 * d;
      st.position = r.vector3(p + ".position", Dim::length, Vec3{-reach, 0.0, level});
      // the waterline diameter is at the local height 0, i.e. at position.z
      const double top = st.position.z + rise, bottom = top - st.height;
      if (!(bottom <= level && top >= level)) {
        throw r.error(top < level || !r.has(p + ".position") ? p + ".height" : p + ".position",
                      fmt::format("the cone does not reach the water surface: it spans z = {:.4g} "
                                  "to {:.4g} m and the water level is {:.4g} m",
                                  bottom, top, level));
      }
      break;
    }
    case StructureKind::cylinder: {
      st.diameter = r.number(p + ".diameter", Dim::length, std::nullopt, positive);
      st.bottom_elevation = r.number(p + ".bottom_elevation", Dim::length, level - 0.5);
      st.top_elevation = r.number(p + ".top_elevation", Dim::length, level + 0.5);
      if (!(st.top_elevation > st.bottom_elevation)) {
        throw r.error(p + ".top_elevation", "must lie above bottom_elevation");
      }
      st.position =
          r.vector3(p + ".position", Dim::length, Vec3{-0.5 * (st.diameter + d), 0.0, 0.0});
      break;
    }
    case StructureKind::plane: {
      st.normal = r.vector3(p + ".normal", Dim::none, std::nullopt);
      const double nl = norm(st.normal);
      if (!(nl > 0.0)) throw r.error(p + ".normal", "must not be the zero vector");
      st.normal = unit(st.normal);
      st.position = r.vector3(p + ".position", Dim::length, std::nullopt);
      break;
    }
    case StructureKind::mesh: {
      st.file = r.string(p + ".file", std::nullopt);
      st.scale = r.number(p + ".scale", Dim::none, 1.0, positive);
      st.position = r.vector3(p + ".position", Dim::length, Vec3{});
      st.file = beside_scenario(r, st.file);
      if (!std::filesystem::exists(st.file)) {
        throw r.error(p + ".file", fmt::format("mesh file '{}' does not exist", st.file));
      }
      break;
    }
  }
}

void read_structures(Reader& r, const Scenario& s, toml::table& root,
                     std::vector<StructureScenario>& out) {
  r.known().insert("structure");
  toml::table* t = root["structure"].as_table();
  if (t == nullptr) {
    if (root.contains("structure")) throw r.error("structure", "expected a table [structure]");
    return;
  }
  if (t->empty()) {
    throw r.error("structure",
                  "the [structure] table is empty: give its kind and keys, or one "
                  "[structure.NAME] table per structure");
  }
  bool single = false;
  for (auto&& [k, v] : *t) {
    if (!v.is_table()) single = true;
  }
  if (single) {
    out.emplace_back();
    read_structure(r, s, "structure", "", out.back());
    return;
  }
  // in the order of the file (the table itself is sorted by name)
  std::vector<std::pair<std::uint32_t, std::string>> order;
  for (auto&& [k, v] : *t) {
    const std::string name(k.str());
    if (!valid_name(name)) {
      throw r.error_at("structure." + name, &v,
                       "a structure's table name is 1 to 64 letters, digits, '_' or '-'");
    }
    order.emplace_back(v.source().begin.line, name);
  }
  std::sort(order.begin(), order.end());
  for (const auto& [line, name] : order) {
    out.emplace_back();
    read_structure(r, s, "structure." + name, name, out.back());
  }
  std::set<std::string> names;
  for (const StructureScenario& st : out) {
    if (!names.insert(st.name).second) {
      throw r.error(st.key_prefix + ".name", fmt::format("two structures are named '{}'", st.name));
    }
  }
}

// A bending test stops after failure: its duration is only a limit (0: none), and it runs
// without gravity by default (sigma_f = 3 F S / (2 b h^2) leaves the self-weight out).
void read_run(Reader& r, RunScenario& run, bool bending) {
  run.duration = r.number("run.duration", Dim::time, bending ? std::optional(0.0) : std::nullopt,
                          bending ? non_negative : positive);
  r.known().insert("run.time_step");
  if (const toml::node* n = r.find("run.time_step");
      n != nullptr && n->value_exact<std::string>() && *n->value_exact<std::string>() == "auto") {
    run.time_step = 0.0;
  } else if (n != nullptr) {
    run.time_step = r.number("run.time_step", Dim::time, std::nullopt, positive);
  }
  run.time_step_safety = r.number("run.time_step_safety", Dim::none, 0.5, open_closed(0.0, 1.0));
  run.seed = static_cast<std::uint64_t>(r.integer("run.seed", 1, 0, INT64_MAX));
  run.threads = static_cast<int>(r.integer("run.threads", 0, 0, 1024));
  run.gravity = r.number("run.gravity", Dim::acceleration, bending ? 0.0 : 9.81, non_negative);
  run.allow_unstable_time_step = r.boolean("run.allow_unstable_time_step", false);
}

// A bending test samples and snapshots at intervals chosen from its estimated time to failure
// (0: automatic) and writes no checkpoints.
void read_output(Reader& r, const RunScenario& run, OutputScenario& o, bool bending) {
  o.force_interval = r.number("output.force_interval", Dim::time, bending ? 0.0 : 1e-3,
                              bending ? non_negative : positive);
  o.snapshot_interval =
      r.number("output.snapshot_interval", Dim::time, bending ? 0.0 : 0.1, non_negative);
  o.checkpoint_interval =
      bending ? 0.0 : r.number("output.checkpoint_interval", Dim::time, 0.1, non_negative);
  o.progress_interval = r.number("output.progress_interval", Dim::time, 2.0, positive);
  if (run.time_step > 0.0 && o.force_interval > 0.0 && o.force_interval < run.time_step) {
    throw r.error("output.force_interval", fmt::format("{} s is shorter than the time step {} s",
                                                       o.force_interval, run.time_step));
  }
}

void read_analysis(Reader& r, const Scenario& s, AnalysisScenario& a) {
  a.structure = r.string("analysis.structure", "");
  if (!a.structure.empty() &&
      std::none_of(s.structures.begin(), s.structures.end(),
                   [&](const StructureScenario& st) { return st.name == a.structure; })) {
    throw r.error("analysis.structure", fmt::format("no structure is named '{}'", a.structure));
  }
  a.start_time = r.number("analysis.start_time", Dim::time, 0.0, non_negative);
  a.lowpass_frequency = r.number("analysis.lowpass_frequency", Dim::frequency, 10.0, non_negative);
  a.rayleigh_fraction =
      r.number("analysis.rayleigh_fraction", Dim::none, 0.5, {Range::open_open, 0.0, 1.0});
  a.floor_fraction = r.number("analysis.floor_fraction", Dim::none, 0.2, half_open(0.0, 1.0));
  a.psd_segment = r.number("analysis.psd_segment", Dim::time, 10.0, positive);
  a.flexural_strength = r.optional_number("analysis.flexural_strength", Dim::pressure, positive);
  if (!a.flexural_strength) a.flexural_strength = s.ice.flexural_strength;
  a.elastic_modulus = r.number("analysis.elastic_modulus", Dim::pressure, 60e6, positive);
  a.poisson_ratio = r.number("analysis.poisson_ratio", Dim::none, 0.3, half_open(0.0, 0.5));
  a.reference = r.string("analysis.reference", "");
  if (!a.reference.empty()) {
    if (!std::filesystem::path(a.reference).is_absolute()) {
      const auto base = std::filesystem::path(r.file()).parent_path();
      a.reference = std::filesystem::absolute(base / a.reference).lexically_normal().string();
    }
    if (!std::filesystem::exists(a.reference)) {
      throw r.error("analysis.reference",
                    fmt::format("reference file '{}' does not exist", a.reference));
    }
  }
}

// Every leaf of the table that no reader asked for is an unknown key.
void check_unknown(const Reader& r, const toml::table& t, const std::string& prefix,
                   const std::set<std::string>& known) {
  for (auto&& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (key == "provenance") continue;  // written by resolved_toml, informative only
    if (k.str().find('.') != std::string_view::npos) {
      throw r.error_at(key, &v,
                       "unknown key: a quoted key with a dot is one key, not a section and a "
                       "key; write it under its [section]");
    }
    if (const toml::table* sub = v.as_table(); sub != nullptr) {
      const bool section = std::any_of(known.begin(), known.end(), [&](const std::string& kk) {
        return kk.size() > key.size() && kk.compare(0, key.size(), key) == 0 &&
               kk[key.size()] == '.';
      });
      if (section) {
        check_unknown(r, *sub, key, known);
        continue;
      }
    } else if (known.count(key) != 0) {
      continue;
    }
    std::string msg = "unknown key";
    std::set<std::string> candidates = known;  // keys and the sections that hold them
    for (const std::string& kk : known) {
      for (std::size_t dot = kk.find('.'); dot != std::string::npos; dot = kk.find('.', dot + 1)) {
        candidates.insert(kk.substr(0, dot));
      }
    }
    candidates.erase(key);
    if (const std::string near = closest(key, candidates); !near.empty()) {
      msg.append(fmt::format("; did you mean '{}'?", near));
    } else {
      msg.append(" (see docs/scenario-format.md)");
    }
    throw r.error_at(key, &v, msg);
  }
}

void record_lines(const toml::table& t, const std::string& prefix,
                  std::map<std::string, int>& out) {
  for (auto&& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    out[key] = static_cast<int>(v.source().begin.line);
    if (const toml::table* sub = v.as_table()) record_lines(*sub, key, out);
  }
}

// Inserts an override at its dotted path, creating tables on the way.
void apply_override(toml::table& root, const Override& o, const std::string& key) {
  toml::node_view<toml::node> parsed;
  toml::table holder;
  try {
    holder = toml::parse("v = " + o.value);
  } catch (const toml::parse_error&) {
    holder = toml::table{};
    holder.insert("v", o.value);  // a bare word: a string
  }
  toml::table* t = &root;
  std::string_view rest = key;
  for (std::size_t dot = rest.find('.'); dot != std::string_view::npos; dot = rest.find('.')) {
    const std::string part(rest.substr(0, dot));
    rest.remove_prefix(dot + 1);
    auto [it, inserted] = t->insert(part, toml::table{});
    toml::table* next = it->second.as_table();
    if (next == nullptr) {
      throw InputError("--set " + o.key + "=" + o.value, 0, o.key,
                       fmt::format("'{}' is a value, not a section", part));
    }
    t = next;
  }
  t->insert_or_assign(std::string(rest), std::move(*holder.get("v")));
}

// structure.KEY addresses the only structure, also when it is written as [structure.NAME];
// structure.NAME.KEY one of several. An override cannot add a structure.
std::string resolve_override_key(const toml::table& root, const Override& o) {
  const std::string& key = o.key;
  if (key.rfind("structure.", 0) != 0) return key;
  const toml::table* t = root["structure"].as_table();
  if (t == nullptr || t->empty()) return key;
  bool named = true;
  std::string names;
  for (auto&& [k, v] : *t) {
    if (!v.is_table()) named = false;
    names.append(names.empty() ? "" : ", ").append(k.str());
  }
  const std::string rest = key.substr(10);
  const std::string first = rest.substr(0, rest.find('.'));
  const std::string given = "--set " + o.key + "=" + o.value;
  if (!named) {
    if (rest.find('.') != std::string::npos && !t->contains(first)) {
      throw InputError(given, 0, key,
                       "this scenario has one structure: its keys are structure.KEY");
    }
    return key;
  }
  if (rest.find('.') == std::string::npos) {
    if (t->size() == 1) return "structure." + std::string(t->cbegin()->first.str()) + "." + rest;
    throw InputError(given, 0, key,
                     fmt::format("this scenario has several structures ({}): name one, as "
                                 "structure.NAME.{}",
                                 names, rest));
  }
  if (!t->contains(first)) {
    std::set<std::string> candidates;
    for (auto&& [k, v] : *t) candidates.insert(std::string(k.str()));
    const std::string near = closest(first, candidates);
    throw InputError(
        given, 0, key,
        fmt::format("no structure '{}' (structures: {}){}; --set cannot add one", first, names,
                    near.empty() ? "" : fmt::format("; did you mean '{}'?", near)));
  }
  return key;
}

// The sections of an ice-structure run after the bonds.
void read_sheet_run(Reader& r, Scenario& s, toml::table& root) {
  read_water(r, s.water);
  if (s.water.enabled && !(s.ice.density < s.water.density)) {
    throw r.error("ice.density", fmt::format("ice of {} kg/m^3 does not float in water of {} "
                                             "kg/m^3",
                                             s.ice.density, s.water.density));
  }
  read_structures(r, s, root, s.structures);
  s.boundary.x_min = r.choice("boundary.x_min", EdgeBoundary::free, edge_names);
  s.boundary.x_max = r.choice("boundary.x_max", EdgeBoundary::roller, edge_names);
  s.boundary.y_min = r.choice("boundary.y_min", EdgeBoundary::roller, edge_names);
  s.boundary.y_max = r.choice("boundary.y_max", EdgeBoundary::roller, edge_names);
  s.boundary.push_velocity = r.number("boundary.push_velocity", Dim::velocity, 0.0, non_negative);
  read_run(r, s.run, false);
  read_output(r, s.run, s.output, false);
  read_analysis(r, s, s.analysis);
}

}  // namespace

InputError Scenario::error(const std::string& key, const std::string& what) const {
  if (auto it = set_by.find(key); it != set_by.end()) return {"--set " + it->second, 0, key, what};
  const auto it = line_of.find(key);
  return {file, it != line_of.end() ? it->second : 0, key, what};
}

Override parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw InputError("--set " + text, 0, "", "expected KEY=VALUE, e.g. --set ice.thickness=0.04");
  }
  Override o{text.substr(0, eq), text.substr(eq + 1)};
  // dotted bare keys: section.key or structure.NAME.key
  bool ok = o.key.front() != '.' && o.key.back() != '.' && o.key.find("..") == std::string::npos;
  for (char c : o.key) {
    ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                c == '_' || c == '-' || c == '.');
  }
  if (!ok) {
    throw InputError(
        "--set " + text, 0, o.key,
        "a key is names joined by dots (letters, digits, '_', '-'), e.g. ice.thickness");
  }
  return o;
}

Scenario parse_scenario(const std::string& text, const std::string& file,
                        const std::vector<Override>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, static_cast<int>(e.source().begin.line), "",
                     fmt::format("malformed TOML: {}", e.description()));
  }
  Reader r(root, file);
  for (const Override& o : overrides) {
    const std::string key = resolve_override_key(root, o);
    apply_override(root, o, key);
    r.overridden[key] = o.key + "=" + o.value;
  }

  Scenario s;
  s.file = file;
  s.source = file;
  if (const auto src = root.at_path("provenance.scenario").value<std::string>()) s.source = *src;
  std::optional<InputError> first;
  try {
    s.title = r.string("title", "");
    s.kind = r.choice("kind", ScenarioKind::ice_structure, scenario_kind_names);
    const bool bending = s.kind == ScenarioKind::three_point_bending;
    read_ice(r, s.ice, bending);
    if (bending) read_bending(r, s);
    const ContactScenario particle_defaults{2.5e6, 2.5e5, 0.2, 0.3};
    read_contact(r, "contact", s.contact, particle_defaults);
    ContactScenario wall_defaults = s.contact;
    wall_defaults.friction = bending ? 0.0 : 0.15;  // bending: frictionless rollers and platen
    read_contact(r, "wall_contact", s.wall_contact, wall_defaults);
    read_bond(r, s, s.bond);
    if (bending) {  // no water, structures, boundaries or load analysis
      s.water.enabled = false;
      read_run(r, s.run, true);
      read_output(r, s.run, s.output, true);
    } else {
      read_sheet_run(r, s, root);
    }
  } catch (const InputError& e) {
    first = e;
  }
  // an unknown key usually explains a missing one (a typo): report it first. After an error the
  // sections after it were not read: their keys are taken from the list of all keys.
  std::set<std::string> known = r.known();
  if (first) {
    for (const std::string& k : scenario_keys()) {
      if (k.rfind("structure.", 0) != 0) {
        known.insert(k);
        continue;
      }
      for (const StructureScenario& st : s.structures) known.insert(st.key_prefix + k.substr(9));
      if (const toml::table* t = root["structure"].as_table()) {
        for (auto&& [name, v] : *t) {
          if (v.is_table()) known.insert("structure." + std::string(name.str()) + k.substr(9));
        }
        known.insert(k);
      }
    }
  }
  check_unknown(r, root, "", known);
  if (first) throw *first;
  s.set_by = r.overridden;
  record_lines(root, "", s.line_of);
  return s;
}

Scenario load_scenario(const std::string& file, const std::vector<Override>& overrides) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "", "cannot open the scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), file, overrides);
}

double parse_stress_option(const std::string& option, const std::string& text) {
  toml::table root;
  try {
    const toml::table parsed = toml::parse("v = " + text);
    if (const auto d = parsed["v"].value<double>()) {
      root.insert(option, *d);
    } else {
      root.insert(option, text);
    }
  } catch (const toml::parse_error&) {
    root.insert(option, text);
  }
  Reader r(root, "");
  return r.number(option, Dim::pressure, std::nullopt, positive);
}

const std::vector<std::string>& scenario_keys() {
  static const std::vector<std::string> keys = [] {
    // the keys a full scenario reads: every kind of structure once
    const std::string base = R"(
[ice]
length = 1.0
width = 1.0
thickness = 0.03
particle_diameter = 0.03
[bond]
strength = 1e5
[run]
duration = 1.0
)";
    std::set<std::string> all;
    for (const char* kind : {"cone", "cylinder", "plane"}) {
      std::string text = base + "[structure]\nkind = \"" + kind + "\"\n";
      if (std::string(kind) == "cone") text += "waterline_diameter = 0.5\ntop_diameter = 0.2\n";
      if (std::string(kind) == "cylinder") text += "diameter = 0.5\n";
      if (std::string(kind) == "plane")
        text += "normal = [1.0, 0.0, 0.0]\nposition = [0.0, 0.0, 0.0]\n";
      toml::table root = toml::parse(text, std::string_view("keys"));
      Reader r(root, "keys");
      Scenario s;
      r.choice("kind", ScenarioKind::ice_structure, scenario_kind_names);
      read_ice(r, s.ice, false);
      read_contact(r, "contact", s.contact, {1, 1, 0, 1});
      read_contact(r, "wall_contact", s.wall_contact, {1, 1, 0, 1});
      read_bond(r, s, s.bond);
      read_water(r, s.water);
      read_structures(r, s, root, s.structures);
      for (const char* e : {"x_min", "x_max", "y_min", "y_max"}) {
        r.choice(std::string("boundary.") + e, EdgeBoundary::free, edge_names);
      }
      r.number("boundary.push_velocity", Dim::velocity, 0.0);
      read_run(r, s.run, false);
      read_output(r, s.run, s.output, false);
      read_analysis(r, s, s.analysis);
      r.string("title", "");
      all.insert(r.known().begin(), r.known().end());
    }
    {  // the bending test's own keys
      toml::table root = toml::parse(base, std::string_view("keys"));
      Reader r(root, "keys");
      Scenario s;
      read_ice(r, s.ice, true);
      read_bending(r, s);
      read_run(r, s.run, true);
      read_output(r, s.run, s.output, true);
      all.insert(r.known().begin(), r.known().end());
    }
    all.insert({"structure.file", "structure.scale"});  // mesh (needs a file to be read)
    all.erase("structure");
    return std::vector<std::string>(all.begin(), all.end());
  }();
  return keys;
}

}  // namespace icedem
