#pragma once
// Trajectory data files as tables of named numeric columns, whatever their format:
//
//   *.csv  the trajectory CSV contract (core/csv.hpp)
//   *.mat  MATLAB files, versions 5 and 7.3 (HDF5), read with libmatio, in one of three layouts:
//          - one real numeric vector per column, named like the CSV columns (t, q1, ..., episode);
//          - a matrix `data` (rows are samples) with a cell array of strings `names`, one per
//            column, and optionally an `episode` vector beside it;
//          - one struct per episode (scalar structs, or the elements of a struct array, in the
//            order the file lists them: a version 7.3 file lists variables by name), each with
//            fields laid out as either of the above; the `episode` column is then made from
//            that order (0, 1, ...).
//
// A .mat table's `lines` are 1-based row numbers. Errors name the file and the variable.

#include <filesystem>

#include "koopctl/core/csv.hpp"

namespace koopctl::io {

/// Whether a data file is read as MATLAB: its extension is `.mat`, case-insensitively.
bool IsMatFile(const std::filesystem::path& path);

/// Reads a CSV or a MATLAB file (chosen by IsMatFile).
CsvTable ReadDataTable(const std::filesystem::path& path);

/// Reads a MATLAB file in one of the layouts above. Throws InputError naming the file and the
/// variable: not a MATLAB file, complex, sparse or non-numeric columns, columns of different
/// lengths, non-finite values, duplicate or missing names, structs with different fields.
CsvTable ReadMatTable(const std::filesystem::path& path);

}  // namespace koopctl::io
