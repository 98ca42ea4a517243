// The resolved scenario: every value a run used, written as TOML that reads back to itself.
#include <fmt/format.h>

#include <toml++/toml.h>
#include <filesystem>
#include <sstream>

#include "icedem/scenario/reader.hpp"
#include "icedem/scenario/scenario.hpp"

namespace icedem {

using namespace scenario_detail;  // NOLINT: the names of the enumerations

std::string resolved_toml(const Scenario& s, const std::string& version) {
  const auto v3 = [](const Vec3& v) { return toml::array{v.x, v.y, v.z}; };
  toml::table root;
  if (!s.title.empty()) root.insert("title", s.title);
  toml::table provenance{{"icedem_version", version},
                         {"scenario", s.source},
                         {"seed", static_cast<std::int64_t>(s.run.seed)}};
  if (s.bond.derived) {
    const BondDerivation& d = *s.bond.derived;
    provenance.insert("bond_strength_from",
                      fmt::format("ice.flexural_strength = {} Pa at D / h = {}: the fit gives "
                                  "sigma_f = {} Pa for bond strength {} Pa (Eq. 6); fit: {}",
                                  d.flexural_strength, d.diameter_ratio, d.fitted_strength,
                                  d.reference_bond_strength, d.fit));
  }
  root.insert("provenance", std::move(provenance));
  const bool bending = s.kind == ScenarioKind::three_point_bending;
  if (bending) root.insert("kind", name_of(s.kind, scenario_kind_names));
  root.insert("ice", toml::table{{"length", s.ice.length},
                                 {"width", s.ice.width},
                                 {"thickness", s.ice.thickness},
                                 {"particle_diameter", s.ice.particle_diameter},
                                 {"density", s.ice.density},
                                 {"packing", name_of(s.ice.packing, packing_names)},
                                 {"size_dispersion", s.ice.size_dispersion},
                                 {"position_jitter", s.ice.position_jitter}});
  root.insert("bond", toml::table{{"tensile_strength", s.bond.tensile_strength},
                                  {"shear_strength", s.bond.shear_strength},
                                  {"normal_stiffness", s.bond.normal_stiffness},
                                  {"shear_stiffness", s.bond.shear_stiffness},
                                  {"radius_multiplier", s.bond.radius_multiplier},
                                  {"damping_ratio", s.bond.damping_ratio},
                                  {"gap_tolerance", s.bond.gap_tolerance}});
  const auto contact = [](const ContactScenario& c) {
    return toml::table{{"normal_stiffness", c.normal_stiffness},
                       {"shear_stiffness", c.shear_stiffness},
                       {"friction", c.friction},
                       {"restitution", c.restitution}};
  };
  root.insert("contact", contact(s.contact));
  root.insert("wall_contact", contact(s.wall_contact));
  if (bending) {
    root.insert("bending", toml::table{{"span", s.bending.span},
                                       {"support_diameter", s.bending.support_diameter},
                                       {"platen_diameter", s.bending.platen_diameter},
                                       {"quasi_static_periods", s.bending.quasi_static_periods},
                                       {"stop_fraction", s.bending.stop_fraction},
                                       {"max_deflection", s.bending.max_deflection}});
    toml::table& b = *root["bending"].as_table();
    if (s.bending.platen_speed > 0.0) {
      b.insert("platen_speed", s.bending.platen_speed);
    } else {
      b.insert("platen_speed", "auto");
    }
  }
  if (!bending)
    root.insert("water", toml::table{{"enabled", s.water.enabled},
                                     {"density", s.water.density},
                                     {"level", s.water.level},
                                     {"drag", s.water.drag},
                                     {"rotational_drag", s.water.rotational_drag},
                                     {"added_mass", s.water.added_mass},
                                     {"current", v3(s.water.current)}});
  toml::table structures;
  for (const StructureScenario& st : s.structures) {
    toml::table t{{"kind", name_of(st.kind, kind_names)},
                  {"name", st.name},
                  {"position", v3(st.position)},
                  {"velocity", st.velocity},
                  {"direction", v3(st.direction)}};
    switch (st.kind) {
      case StructureKind::cone:
        t.insert("waterline_diameter", st.waterline_diameter);
        t.insert("cone_angle_deg", st.cone_angle_deg);
        t.insert("top_diameter", st.top_diameter);
        t.insert("height", st.height);
        break;
      case StructureKind::cylinder:
        t.insert("diameter", st.diameter);
        t.insert("bottom_elevation", st.bottom_elevation);
        t.insert("top_elevation", st.top_elevation);
        break;
      case StructureKind::plane:
        t.insert("normal", v3(st.normal));
        break;
      case StructureKind::mesh:
        t.insert("file", std::filesystem::absolute(st.file).lexically_normal().string());
        t.insert("scale", st.scale);
        break;
    }
    if (st.key_prefix == "structure") {
      structures = std::move(t);
    } else {
      structures.insert(st.name, std::move(t));
    }
  }
  if (!s.structures.empty()) root.insert("structure", std::move(structures));
  const auto edge = [](EdgeBoundary e) { return name_of(e, edge_names); };
  if (!bending)
    root.insert("boundary", toml::table{{"x_min", edge(s.boundary.x_min)},
                                        {"x_max", edge(s.boundary.x_max)},
                                        {"y_min", edge(s.boundary.y_min)},
                                        {"y_max", edge(s.boundary.y_max)},
                                        {"push_velocity", s.boundary.push_velocity}});
  toml::table run{{"duration", s.run.duration},
                  {"time_step_safety", s.run.time_step_safety},
                  {"seed", static_cast<std::int64_t>(s.run.seed)},
                  {"threads", s.run.threads},
                  {"gravity", s.run.gravity},
                  {"allow_unstable_time_step", s.run.allow_unstable_time_step}};
  if (s.run.time_step > 0.0) {
    run.insert("time_step", s.run.time_step);
  } else {
    run.insert("time_step", "auto");
  }
  root.insert("run", std::move(run));
  root.insert("output", toml::table{{"force_interval", s.output.force_interval},
                                    {"snapshot_interval", s.output.snapshot_interval},
                                    {"checkpoint_interval", s.output.checkpoint_interval},
                                    {"progress_interval", s.output.progress_interval}});
  if (bending) root["output"].as_table()->erase("checkpoint_interval");
  toml::table analysis{{"structure", s.analysis.structure},
                       {"start_time", s.analysis.start_time},
                       {"lowpass_frequency", s.analysis.lowpass_frequency},
                       {"rayleigh_fraction", s.analysis.rayleigh_fraction},
                       {"floor_fraction", s.analysis.floor_fraction},
                       {"psd_segment", s.analysis.psd_segment},
                       {"elastic_modulus", s.analysis.elastic_modulus},
                       {"poisson_ratio", s.analysis.poisson_ratio},
                       {"reference", s.analysis.reference}};
  if (s.analysis.flexural_strength) {
    analysis.insert("flexural_strength", *s.analysis.flexural_strength);
  }
  if (!bending) root.insert("analysis", std::move(analysis));
  std::ostringstream out;
  out << "# Resolved scenario: every value this run used, in SI units (m, s, kg, N, Pa).\n"
      << "# Written by icedem " << version << "; `icedem run` reads it back unchanged.\n";
  const auto real = [](double d) {
    // shortest text that reads back to the same double
    std::string t = fmt::format("{}", d);
    if (t.find_first_of(".einf") == std::string::npos) t.append(".0");
    return t;
  };
  const auto value = [&real](const toml::node& n) -> std::string {
    if (const auto d = n.value_exact<double>()) return real(*d);
    if (const toml::array* a = n.as_array()) {
      std::string t = "[";
      for (std::size_t k = 0; k < a->size(); ++k) {
        t.append(k > 0 ? ", " : "").append(real(*a->get(k)->value<double>()));
      }
      return t + "]";
    }
    std::ostringstream o;
    o << toml::toml_formatter(n, toml::format_flags::none);
    return o.str();
  };
  const auto section = [&](const std::string& name, const toml::table& t) {
    out << "\n[" << name << "]\n";
    for (auto&& [k, v] : t) {
      if (!v.is_table()) out << k.str() << " = " << value(v) << "\n";
    }
  };
  if (const toml::node* t = root.get("title")) out << "\ntitle = " << value(*t) << "\n";
  if (const toml::node* t = root.get("kind")) out << "kind = " << value(*t) << "\n";
  for (const char* name : {"provenance", "ice", "bending", "bond", "contact", "wall_contact",
                           "water", "structure", "boundary", "run", "output", "analysis"}) {
    const toml::table* t = root[name].as_table();
    if (t == nullptr) continue;
    bool leaves = false;
    for (auto&& [k, v] : *t) leaves = leaves || !v.is_table();
    if (leaves) section(name, *t);
    if (std::string_view(name) == "structure" && !leaves) {
      for (const StructureScenario& st : s.structures) {  // in the scenario's order
        section("structure." + st.name, *(*t)[st.name].as_table());
      }
    }
  }
  return out.str();
}

}  // namespace icedem
