#pragma once
/// @file What `uvd-policy table` writes and prints: table.json (the spec, every cell with its
/// rollouts, the rows), one cell's file of a job array (cells/cell-I.json) and reading it back,
/// the printed tables and table.png.

#include <nlohmann/json.hpp>
#include <string>

#include "clients/policy/table_sweep.h"

namespace uvd::policy {

/// How the table was configured, for its files (the options that are not in the spec).
struct TableLabels {
  std::string encoder;          ///< --encoder as given.
  std::string subgoal_encoder;  ///< --subgoal-encoder as given (empty: --encoder's).
  std::string timing;           ///< --timing.
};

/// One cell: its method, partition, orders, counts per protocol, rollouts, loss and time.
nlohmann::json cell_json(const SweepSpec& spec, const SweepCell& cell);

/// A cell written by cell_json. Throws std::invalid_argument naming `source` and the field.
SweepCell cell_from_json(const nlohmann::json& j, const std::string& source);

/// table.json: the spec, the totals of `r`, its rows and cells.
nlohmann::json table_json(const SweepSpec& spec, const SweepResult& r, const TableLabels& labels);

/// Prints both tables (the authors' protocol; new initial states if the spec has them).
void print_tables(const SweepSpec& spec, const std::vector<SweepRow>& rows);

/// table.png: a bar per method and column, with its std over partitions.
void write_table_chart(const std::string& path, const SweepSpec& spec,
                       const std::vector<SweepRow>& rows, const TableLabels& labels);

}  // namespace uvd::policy
