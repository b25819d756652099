#pragma once
// What each `resotherm db` subcommand runs on the calibration database at
// `url`: one call each, returning the text to print (a JSON document with
// `json`). io::DataError for a database, unit or file that fails.
#include <functional>
#include <string>
#include <vector>

namespace resotherm::workflow {

struct DbRequest {
  std::string url;                  // sqlite:PATH or postgresql://...
  bool json = false;
  std::string unit;                 // model, history; import: the id for a single file
  int version = 0;                  // model: 0 = the latest
  std::string out;                  // model: the file ("-" = stdout); export: the folder
  double z_threshold = 3.5;         // stats: out of family beyond this robust z
  std::string limits;               // stats: limits JSON file, "" none
  std::vector<std::string> files;   // import
  bool all_versions = false;        // export
};

std::string db_units(const DbRequest& r);    // each unit's latest calibration
std::string db_history(const DbRequest& r);  // every version of r.unit
std::string db_stats(const DbRequest& r);    // the lot's distributions and outliers
std::string db_model(const DbRequest& r);    // writes r.unit's model to r.out; the line says what ("" for stdout)
// Stores r.files, every file read first; `stored` gets a line per file as it is stored.
void db_import(const DbRequest& r, const std::function<void(const std::string&)>& stored);
std::string db_export(const DbRequest& r);   // each unit's latest model (or every version) into r.out

}  // namespace resotherm::workflow
