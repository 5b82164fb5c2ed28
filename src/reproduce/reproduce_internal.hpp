#pragma once
// Shared pieces of `ismc reproduce` (src/reproduce/*.cpp): the runs, the DLCC searches, the report context.
// Private to the reproduce sources.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "ismc/analysis/dlcc.hpp"
#include "ismc/io/csv_read.hpp"
#include "ismc/io/document.hpp"
#include "ismc/io/gnuplot.hpp"
#include "ismc/io/scenario.hpp"
#include "ismc/io/staged_directory.hpp"

namespace ismc::reproduce {

namespace fs = std::filesystem;
using report::Cell;
using report::Columns;
using report::Document;
using report::Figure;
using report::Panel;
using report::Series;
using report::Table;

// Colours: SMC and ISMC contrast (red / blue), the reference is black, limits grey.
inline constexpr const char* kSmcColour = "#d62728";
inline constexpr const char* kIsmcColour = "#1f77b4";
inline constexpr const char* kRefColour = "#000000";
inline constexpr const char* kBoundColour = "#7f7f7f";
inline constexpr const char* kExtraColour = "#ff7f0e";  // a second ISMC case (heavier payload, other start)
inline constexpr const char* kJointColours[6] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"};

// The paper's numbers (Table 3, Sections 6.2.1 and 6.2.2).
inline constexpr double kPaperSmcMaxU1 = 127.1296, kPaperSmcMaxU2 = 51.5406, kPaperSmcMaxErr = 0.0054;
inline constexpr double kPaperIsmcMaxU1 = 6.8886, kPaperIsmcMaxU2 = 3.3870, kPaperIsmcMaxErr = 0.0023;
inline constexpr double kPaperPtpDlccKg = 0.920, kPaperTrackDlccKg = 0.700;
inline constexpr double kPtpDelta_m = 0.02, kTrackBound_m = 0.010;

/// One closed-loop run with its per-sample record (the columns of trajectory.csv).
struct Run {
  std::string key;
  Scenario scenario;
  ScenarioResult result;
  report::CsvData trace;
  bool done = false;
  const std::vector<double>& col(const std::string& name) const { return trace.column(name); }
};

/// Runs the scenario with its record written to scratch / (key + ".csv"), reads it back and removes it.
void run_traced(Run& run, const fs::path& scratch);

/// A DLCC search as the report uses it: the options, and the result or why there is none.
struct DlccOutcome {
  std::string label;      ///< e.g. "ptp, whole run"
  ControllerType controller = ControllerType::ismc;
  DlccOptions options;
  bool computed = false;  ///< false: no number may be printed; `error` says why
  std::string error;
  DlccResult result;
};

/// The one place the report obtains a DLCC: find_dlcc() of analysis/dlcc.hpp on the scenario. Never
/// throws: a failure leaves computed == false with the message.
void compute_dlcc(DlccOutcome& out, const Scenario& scenario);

/// Everything computed before the report is written.
struct Results {
  fs::path examples;
  Scenario tl_smc_file, tl_ismc_file, ptp_file, track_file;
  Run tl_smc, tl_ismc, ptp_ismc, ptp_smc, track_ismc, track_on_path;
  Run ptp_at_dlcc, track_at_dlcc;  ///< ISMC at its computed DLCC (empty when it was not computed)
  /// Keys: "<case>/<controller>", case one of ptp, ptp_end_of_motion, track_path_start, track_whole,
  /// track_on_path_whole.
  std::map<std::string, DlccOutcome> dlcc;
  double compute_s = 0.0;
  int threads = 1;
};

/// The report under construction: its folder, document, figures to draw and data files written.
struct Context {
  fs::path root;
  report::Document doc;
  std::vector<Figure> figures;
  std::vector<std::string> csv_files;

  void csv(const std::string& rel, const std::string& text) {
    report::write_text(root / rel, text);
    csv_files.push_back(rel);
  }
  void table(const std::string& caption, const Table& t, const std::string& rel) {
    csv(rel, t.csv());
    doc.table(caption, t, rel);
  }
  void figure(Figure f, const std::string& caption, const std::string& csv_rel) {
    doc.figure(f.png, caption, csv_rel);
    figures.push_back(std::move(f));
  }
};

// Sections of the report (one source file each).
void section_w(Context& ctx);
void section_two_link(Context& ctx, const Results& r);
void section_ptp(Context& ctx, const Results& r);
void section_tracking(Context& ctx, const Results& r);
void section_dlcc_table(Context& ctx, const Results& r);
void section_differences(Context& ctx, const Results& r);

// Small helpers.
std::string fmt_kg(double kg);                      ///< "0.920 kg"
DlccOptions dlcc_options(DlccCriterion c, bool from_path_start);  ///< the settings of every search here
std::string dlcc_text(const DlccOutcome& o);        ///< "0.921 kg" or "not computed (why)"
std::string binding_text(const DlccOutcome& o);     ///< "torque bound, joint 3 (lower) at 1.234 s"
std::vector<double> every(const std::vector<double>& v, std::size_t stride);  ///< v[0], v[stride], ... and the last
std::vector<double> scaled(const std::vector<double>& v, double k);
/// Reference colour and style helpers for Series.
Series line(std::string csv, std::string cols, std::string title, std::string colour, double width = 1.6,
            int dash = 1);
const char* controller_name(ControllerType t) noexcept;  ///< "SMC", "BL-SMC", "ISMC", "CTC", "PD"

}  // namespace ismc::reproduce
