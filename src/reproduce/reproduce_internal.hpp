#pragma once
// Shared pieces of `ismc reproduce` (src/reproduce/*.cpp): the runs, the DLCC searches, the report context,
// the facts the prose reads from the scenarios, and the paper's numbers. Private to the reproduce sources.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "ismc/analysis/dlcc.hpp"
#include "ismc/control/registry.hpp"
#include "ismc/io/csv_read.hpp"
#include "ismc/io/document.hpp"
#include "ismc/io/gnuplot.hpp"
#include "ismc/io/scenario.hpp"
#include "ismc/io/staged_directory.hpp"
#include "ismc/run/run.hpp"
#include "ismc/run/trace.hpp"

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

// ---- the paper's numbers (only ever printed labelled as the paper's) ---------------------------------------

// Table 3 and the DLCC of Sections 6.2.1 and 6.2.2.
inline constexpr double kPaperSmcMaxU1 = 127.1296, kPaperSmcMaxU2 = 51.5406, kPaperSmcMaxErr = 0.0054;
inline constexpr double kPaperIsmcMaxU1 = 6.8886, kPaperIsmcMaxU2 = 3.3870, kPaperIsmcMaxErr = 0.0023;
inline constexpr double kPaperPtpDlccKg = 0.920, kPaperTrackDlccKg = 0.700;
/// Section 6.1: the two-link arm's payload of Table 2 and the disturbance added to it (kg).
inline constexpr double kPaperTwoLinkPayloadKg = 0.5, kPaperTwoLinkDisturbanceKg = 0.1;
/// The motor the paper finds at its bound in the tracking DLCC (1-based) and which bound.
inline constexpr int kPaperTrackBindingJoint = 3;
inline constexpr const char* kPaperTrackBindingBound = "lower";

/// The gains the paper gives: Section 6.1 (both joints of the two-link arm), Table 5 (6R point to point),
/// Table 6 (6R tracking). A single value applies to every joint.
enum class PaperGains { two_link_smc, two_link_ismc, table5, table6 };
std::vector<ControllerSetting> paper_gains(PaperGains which);
const char* paper_gains_source(PaperGains which);  ///< "Section 6.1", "Table 5", "Table 6"

// ---- the two sensings every comparison of sections 7 and 8 runs -----------------------------------------------

/// Ideal measurement, and the paper's board as section 7 models it (its 12-bit ADC, the speed by the difference
/// of the angles over the period, low-passed at 20 Hz), as the `--set` overrides of a scenario.
inline constexpr const char* kIdealSensing = "sensors={quantize: false, velocity: true}";
inline constexpr const char* kBoardSensing = "sensors={quantize: true, velocity: difference, lowpass_hz: 20}";

// ---- our settings of the DLCC searches ---------------------------------------------------------------------

inline constexpr double kPtpDelta_m = 0.02, kTrackBound_m = 0.010;

/// The laws whose DLCC section 5 searches, tabulates and draws: the first five of the registry (the paper's
/// sliding-mode laws and the two references), named here so that a law appended to the registry leaves that
/// section, its tables and its data files as they were. The laws after them (super-twisting, adaptive SMC) are
/// compared in the board-sensing section instead.
inline constexpr ControllerType kDlccSectionLaws[] = {ControllerType::smc, ControllerType::bl_smc, ControllerType::ismc,
                                                      ControllerType::ctc, ControllerType::pd};

// ---- the runs and the searches -----------------------------------------------------------------------------

/// One closed-loop run with its per-sample record (the columns of trajectory.csv).
struct Run {
  std::string key;
  Scenario scenario;
  ScenarioResult result;
  Trace trace;  ///< every sample of the run, in memory (run/trace.hpp)
  bool done = false;
  /// A column of the trace by its trajectory.csv name (a copy).
  std::vector<double> col(const std::string& name) const {
    const std::span<const double> c = trace.column(name);
    return {c.begin(), c.end()};
  }
};

/// Runs the scenario and keeps its trace.
void run_traced(Run& run);

/// A DLCC search as the report uses it: the options, and the result or why there is none.
struct DlccOutcome {
  ControllerType controller = ControllerType::ismc;
  DlccOptions options;
  bool computed = false;  ///< false: no number may be printed; `error` says why
  std::string error;
  DlccResult result;
};

/// The one place the report obtains a DLCC: find_dlcc() of analysis/dlcc.hpp on the scenario. Never
/// throws: a failure leaves computed == false with the message.
void compute_dlcc(DlccOutcome& out, const Scenario& scenario);

/// One cell of the board-sensing grid (reproduce_board.cpp): a law, a sensing chain and a period on one case.
/// The variant is built from the case's scenario file through the reader's overrides (strings, as
/// `ismc simulate --set` takes them); a law or an estimator this build does not know leaves available false
/// and the reader's message in `error`.
struct BoardCell {
  std::size_t law = 0, sensing = 0, period = 0;  ///< indices into the grid's lists (reproduce_board.cpp)
  std::string file;                              ///< the scenario file the variant starts from
  std::vector<std::string> overrides;            ///< "key=value" texts applied when it is read
  std::string law_keyword;                       ///< controller.type of the variant
  bool available = false;
  std::string error;                             ///< why the variant could not be built
  bool law_changed = false;                      ///< another law than the file's (with_controller())
  std::string file_law_label;                    ///< the file's law, when changed
  std::vector<std::string> kept;                 ///< parameters kept from the file's law
  Scenario scenario;
  ScenarioResult result;
  /// The tool error on the path: from the first sample within kTrackBound_m of it to the run's end (the window
  /// of section 4's tracking DLCC), read from the run's trace; NaN if the tool never comes that close.
  double on_path_from_s = 0.0, on_path_max_error = 0.0, on_path_rms_error = 0.0;
  bool done = false;
};

/// The grid of one case: every law x sensing x period.
struct BoardCase {
  std::string key;    ///< "two_link", "iust6r_track": the CSV's and figure's names
  std::string title;  ///< "the two-link Table 3 case"
  double ismc_slope = 0.0;  ///< largest f_b/eps + gamma over the joints of the case's ISMC file (1/s)
  std::vector<BoardCell> cells;
};

struct Results;
/// Plans the board-sensing grid of both cases into r.board (no run yet).
void plan_board(Results& r);
/// Builds the cell's scenario (never throws: an unknown keyword leaves available false) and runs it, recording
/// into `trace` (one per worker, reused: its storage grows to the longest run and stays).
void run_board_cell(BoardCell& cell, Trace& trace);

/// Everything computed before the report is written.
struct Results {
  fs::path examples;
  Scenario tl_smc_file, tl_ismc_file, ptp_file, track_file;
  Run tl_smc, tl_ismc, ptp_ismc, ptp_smc, track_ismc, track_on_path;
  Run ptp_at_dlcc;   ///< ISMC at its computed PTP DLCC (empty when it was not computed)
  Run track_at_dlcc; ///< ISMC started on the path at its tracking DLCC (empty when it was not computed)
  /// The tracking run from x(0) on the arm without armature, plant and controller model alike (result only).
  Run track_no_armature;
  /// Keys: "<case>/<controller>", case one of ptp, ptp_end_of_motion, ptp_no_armature, track_on_path (the
  /// arm started on the path), track_x0 (the scenario's initial state, the path window from the zero-payload
  /// run's entry time).
  std::map<std::string, DlccOutcome> dlcc;
  /// Section 7: the laws on the board's sensing, per case (plan_board()).
  std::vector<BoardCase> board;
  double board_s = 0.0;  ///< wall time of the board grid's runs (s)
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

// Sections of the report (one source file each, reproduce_differences split in two).
void section_w(Context& ctx, const Results& r);
void section_two_link(Context& ctx, const Results& r);
void section_ptp(Context& ctx, const Results& r);
void section_tracking(Context& ctx, const Results& r);
void section_dlcc_table(Context& ctx, const Results& r);
void section_differences(Context& ctx, const Results& r);
void section_board(Context& ctx, const Results& r);

// ---- facts read from a scenario (reproduce_facts.cpp) -------------------------------------------------------

/// Largest |g_i(q_d)| over the reference's path (N m); NaN for an arm that is not planar two-link.
double max_gravity_torque(const Scenario& sc);

/// Parameter `name` of the scenario's law on each joint: as the file gives it, else the law's default.
/// Empty if the law has no parameter of that name.
std::vector<double> param_values(const Scenario& sc, const std::string& name);
/// "name = value, ..." for the parameters the file gives, in its order (values_text for each).
std::string gains_text(const Scenario& sc);
/// "name = default unit, ..." for the parameters of law t that are not in `except`.
std::string defaults_text(ControllerType t, const std::vector<std::string>& except);
/// Whether the scenario's law has the paper's gains `which` on every joint.
bool has_paper_gains(const Scenario& sc, PaperGains which);
/// "the paper's gains of Table 5" or "not the paper's gains of Table 5, which are ISMC lambda = 10, ...".
std::string paper_gains_note(const Scenario& sc, PaperGains which);
/// "2" when every value is the same, else "(10, 10, 10, 10, 50, 50)" (shortest decimals).
std::string values_text(const std::vector<double>& v);
/// "(0.0533, 0.4585, 0.4033)" with `digits` significant digits.
std::string point_text(const Vec3<double>& p, int digits = 4);
/// "(-0.1, -0.44, 0.2, 0.65, -1.1, 0)" (shortest decimals that read back).
std::string joints_text(const Eigen::VectorXd& q);

/// The reference's desired tool point at every sample.
std::vector<Vec3<double>> desired_path(const Scenario& sc);
/// Time (s) of the first sample after which the desired tool point no longer changes: the end of the motion.
double motion_end_s(const Scenario& sc);
/// Time (s) of the last sample of a complete run.
double run_end_s(const Scenario& sc);
/// Largest distance (m) of the reference's desired tool point from the paper's printed tracking polynomials
/// (Section 6.2.2) at the same time.
double deviation_from_paper_path(const Scenario& sc);
/// Whether the plant starts on the reference's first sample, both at rest (|qd| <= 1e-9 rad/s).
bool starts_at_rest_on_reference(const Scenario& sc);
/// Whether the plant starts at rest.
bool starts_at_rest(const Scenario& sc);

/// A planar circle fitted to a path: centre, radius and how far the points stray from it.
struct CircleFit {
  Vec3<double> centre = Vec3<double>::Zero();
  double radius = 0.0, radial_spread = 0.0;  ///< mean distance from the centre; max - min of it (m)
  double turns = 0.0;                        ///< angle swept about the centre / 2 pi
};
CircleFit fit_circle(const std::vector<Vec3<double>>& path);
/// "a circle of radius 0.5 m about (1, 0, 0) m, one turn in 11 s from rest to rest" or, for a path that is not
/// a circle, its length and end points.
std::string path_text(const Scenario& sc);

/// "12 s at a 1 ms control period, RK4 with a 1 ms step".
std::string sim_text(const Scenario& sc);
/// "RK4 with a 1 ms step" or "Dormand-Prince (rtol ..., atol ...)".
std::string integrator_text(const Scenario& sc);
/// The sensor chain in words ("ideal sensors (...)" or what is quantised, filtered, delayed).
std::string sensors_text(const Scenario& sc);
/// Friction in words: none, or the model's coefficients.
std::string friction_text(const Scenario& sc);

// ---- small helpers (reproduce_common.cpp) ------------------------------------------------------------------

std::string fmt_kg(double kg);                      ///< "0.920 kg"
DlccOptions dlcc_options(DlccCriterion c, bool from_path_start);  ///< the settings of every search here
std::string dlcc_text(const DlccOutcome& o);        ///< "0.921 kg" or "not computed (why)"
std::string binding_text(const DlccOutcome& o);     ///< "torque bound, joint 3 (lower) at 1.234 s"
/// Whether a command reached an eq. (4.1) bound in any run of the search: "no (0 of 33 runs)" or "yes (12 of
/// 33 runs, the lightest 1.200 kg)".
std::string bound_touch_text(const DlccOutcome& o);
/// Whether the search found a capacity that a run can carry (bracketed, above zero).
bool has_capacity(const DlccOutcome& o) noexcept;
std::vector<double> every(const std::vector<double>& v, std::size_t stride);  ///< v[0], v[stride], ... and the last
std::vector<double> scaled(const std::vector<double>& v, double k);
/// |p - p_des| per sample of a run's record, times `scale`.
std::vector<double> tool_error(const Run& r, double scale = 1.0);
/// The largest tool error |p - p_d| (m) over the samples at or before t_end_s (NaN for a run not done).
double max_tool_error_until(const Run& r, double t_end_s);
/// The same over a trace (its columns read in place).
double max_tool_error_until(const Trace& trace, double t_end_s);
/// First time the tool of a run is within `bound` of its desired point; NaN if never.
double first_time_within(const Run& r, double bound);
/// "completed (7 s)" or "**stopped** at t = ... (status, quantity, controller: ...)".
std::string run_state(const Run& r);
/// A heat-map panel of one CSV: a box per cell coloured by the palette (`boxes_columns`: x:y:dx:dy:colour) and
/// a black text label on it (`label_columns`: x:y:text), no key.
Panel heat_map_panel(std::string title, std::string xlabel, std::string extra, const std::string& csv,
                     std::string boxes_columns, std::string label_columns, const char* label_font);
/// Reference colour and style helpers for Series.
Series line(std::string csv, std::string cols, std::string title, std::string colour, double width = 1.6,
            int dash = 1);
const char* controller_name(ControllerType t) noexcept;  ///< "SMC", "BL-SMC", "ISMC", "CTC", "PD"
/// "agrees" or "does not agree", for the verdicts on the paper's statements.
const char* verdict(bool agrees) noexcept;

}  // namespace ismc::reproduce
