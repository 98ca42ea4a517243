// The run's two record files, written and read by this one module:
//  forces.csv: time_s, then per structure NAME_ice_load_N (at the row's instant),
//              NAME_ice_load_mean_N (the mean over the output interval that ends at the row: the
//              impulse of every step in it divided by its length), NAME_ice_load_max_N (the
//              largest load of any step in that interval), NAME_Fx_N .. NAME_Fz_N,
//              NAME_Mx_Nm .. NAME_Mz_Nm, NAME_contacts; then broken_bonds (bonds broken so far).
//              The first row (t = 0) closes no interval: its mean and maximum are its load;
//  breaks.csv: one row per bond failure: time_s, step, bond, particle_i, particle_j, mode
//              (tension | shear), x_m, y_m, z_m (where), sigma_Pa, tau_Pa (peak stresses) and
//              bending_sigma_Pa (the bending part of sigma).
// Readers throw InputError naming the file and line.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "icedem/core/bonds.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem {

// ---- forces.csv

// One structure's load at one instant.
struct StructureLoadSample {
  double ice_load = 0.0;       // the load against the drive direction [N]
  double interval_mean = 0.0;  // its mean over the output interval ending now [N]
  double interval_max = 0.0;   // its largest value of any step in that interval [N]
  Vec3 force, moment;          // [N], [N m]
  std::size_t contacts = 0;
  // a structure on springs: its motion relative to its mount (columns only for such)
  bool mounted = false;
  Vec3 displacement, velocity, acceleration;  // [m], [m/s], [m/s^2]
};

// The header line (with its newline) for structures with these names; mounted[k] (where given)
// adds structure k's motion on its springs: NAME_ux_m ... NAME_az_m_per_s2.
std::string forces_csv_header(const std::vector<std::string>& structure_names,
                              const std::vector<bool>& mounted = {});
// One row (with its newline); `time_decimals` digits after the point for the time.
std::string forces_csv_row(double time, int time_decimals,
                           const std::vector<StructureLoadSample>& loads, std::size_t broken);

// One structure's ice-load column of a forces.csv.
struct LoadRecord {
  std::string file;                // the forces.csv it was read from ("" when made in memory)
  std::string structure;           // the structure whose ice load it is
  std::vector<double> time, load;  // [s], [N] at the rows' instants
  // the interval means and maxima [N]; empty for a record written before they were kept
  std::vector<double> interval_mean, interval_max;
  [[nodiscard]] bool has_interval() const { return !interval_mean.empty(); }
};

// Reads the `NAME_ice_load_N` column of forces.csv (the first structure's when `structure` is
// empty) and, when the record has them, its interval mean and maximum. The record must be whole:
// every row complete with its line end and finite values, the times increasing at one interval
// (the last row, the run's end, may come sooner); else InputError names the file and line.
LoadRecord read_load_record(const std::string& forces_csv, const std::string& structure);

// ---- breaks.csv

extern const char* const breaks_csv_header;  // with its newline
// Writes breaks[from..] as rows.
void write_break_rows(std::FILE* f, const std::vector<BondBreak>& breaks, std::size_t from);

// The columns of breaks.csv that the analysis uses, one entry per break.
struct BreakRecord {
  std::vector<double> time, x, y;   // [s], [m]
  std::vector<std::uint32_t> bond;  // the bond's index in the model
  std::vector<bool> tension;        // false: shear
  std::vector<double> sigma;        // peak tensile stress [Pa]
  std::vector<double> bending;      // its bending part [Pa]; empty when the record predates it
  bool has_bending = false;
  [[nodiscard]] std::size_t size() const { return time.size(); }
};

// Reads breaks.csv; an empty file is a record without breaks. Rows are complete and in time
// order (several in one step share its time); else InputError names the file and line.
BreakRecord read_break_record(const std::string& breaks_csv);

// The named columns of a CSV file written by icedem (peaks.csv, breaking.csv, ...): one vector
// per name, in the order given, an empty cell read as NaN. A missing file reads as no rows.
// Throws InputError naming the file and line for a missing column or a value that is not a
// number.
std::vector<std::vector<double>> read_csv_columns(const std::string& csv,
                                                  const std::vector<std::string>& names);

}  // namespace icedem
