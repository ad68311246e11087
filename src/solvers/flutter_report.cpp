// Writers of flutter_report.hpp.
#include "solvers/flutter_report.hpp"

#include <cstdio>
#include <sstream>

namespace sdeu {

Json structure_json(const TypicalSection &s) {
  Json j = Json::object();
  j["a"] = s.a;
  j["x_alpha"] = s.x_alpha;
  j["r_alpha2"] = s.r_alpha2;
  j["omega_ratio"] = s.omega_ratio;
  j["mu"] = s.mu;
  j["g_h"] = s.g_h;
  j["g_alpha"] = s.g_alpha;
  j["pitch_axis"] = s.pitch_axis();
  return j;
}

Json structure_json(const FlutterStructure &s, const std::string &file) {
  Json j = Json::object(), modes = Json::array();
  j["file"] = file;
  j["mu"] = s.mu;
  const auto w = structural_frequencies(s);
  for (Eigen::Index i = 0; i < s.dofs(); ++i) {
    Json m = Json::object();
    m["name"] = s.names[i];
    m["lfd_mode"] = s.lfd_modes[i];
    m["mass"] = s.mass(i, i).real();
    m["stiffness"] = s.stiffness(i, i).real();
    m["damping"] = s.stiffness(i, i).imag() / s.stiffness(i, i).real();
    modes.push(m);
  }
  j["modes"] = modes;
  Json f = Json::array();
  for (double x : w) f.push(x);
  j["frequencies_in_vacuum"] = f;
  return j;
}

std::string structure_text(const TypicalSection &s) {
  char line[256];
  std::snprintf(line, sizeof line, "typical section: a = %g, x_alpha = %g, r_alpha^2 = %g, w_h/w_alpha = %g, mu = %g, g_h = %g, g_alpha = %g\n",
                s.a, s.x_alpha, s.r_alpha2, s.omega_ratio, s.mu, s.g_h, s.g_alpha);
  return line;
}

std::string structure_text(const FlutterStructure &s, const std::string &file) {
  std::ostringstream os;
  os << "modal structure " << file << ": mu = " << s.mu << ", " << s.dofs() << " modes (";
  const auto w = structural_frequencies(s);
  for (Eigen::Index i = 0; i < s.dofs(); ++i) os << (i ? ", " : "") << s.names[i];
  os << "), frequencies in vacuum per omega_ref";
  for (double x : w) os << " " << x;
  os << "\n";
  return os.str();
}

namespace {

Json point_json(double mach, const FlutterPoint &f) {
  Json p = Json::object();
  p["mach"] = mach;
  p["speed_index"] = f.speed_index;
  p["reduced_speed"] = f.reduced_speed;
  p["frequency_ratio"] = f.frequency_ratio;
  p["k_red"] = f.k_red;
  p["branch"] = f.branch;
  p["extrapolated"] = f.extrapolated;
  return p;
}

} // namespace

Json flutter_json(const std::string &case_name, const Json &structure, const std::string &method,
                  const std::vector<FlutterMachResult> &machs) {
  Json j = Json::object();
  j["case"] = case_name;
  j["method"] = method;
  j["definitions"] = "speed_index V = U/(b w_alpha sqrt(mu)), reduced_speed U/(b w_alpha), frequency_ratio w/w_alpha, "
                     "k_red = w c/U on the chord c = 2b; damping g = 2 Re(p)/Im(p) (p-k) or the V-g damping (k)";
  j["structure"] = structure;
  Json points = Json::array(), list = Json::array();
  for (const auto &m : machs) {
    if (!m.result.flutter.empty()) points.push(point_json(m.mach, m.result.flutter.front()));
    Json e = Json::object();
    e["mach"] = m.mach;
    e["status"] = m.status;
    Json ks = Json::array();
    for (double k : m.k_red) ks.push(k);
    e["k_red_computed"] = ks;
    Json fl = Json::array();
    for (const auto &f : m.result.flutter) fl.push(point_json(m.mach, f));
    e["flutter"] = fl;
    e["divergence_speed_index"] = m.result.divergence_speed_index > 0 ? Json(m.result.divergence_speed_index) : Json();
    e["speed_index_before_refinement"] =
        m.speed_index_before_refinement > 0 ? Json(m.speed_index_before_refinement) : Json();
    Json br = Json::array();
    for (const auto &b : m.result.branches) {
      Json jb = Json::object(), v = Json::array(), w = Json::array(), g = Json::array(), k = Json::array();
      for (const auto &p : b) v.push(p.speed_index), w.push(p.frequency_ratio), g.push(p.damping), k.push(p.k_red);
      jb["speed_index"] = v;
      jb["frequency_ratio"] = w;
      jb["damping"] = g;
      jb["k_red"] = k;
      br.push(jb);
    }
    e["branches"] = br;
    e["refinement_passes"] = m.refinement_passes;
    if (!m.schur.empty()) { // the coupled eigenproblem's iterations, from the p-k points
      Json sc = Json::array();
      for (const auto &r : m.schur) {
        Json js = Json::object();
        js["pk_start"] = point_json(m.mach, r.start);
        js["converged"] = r.converged;
        js["speed_iterations"] = r.speed_iterations;
        js["eigen_iterations"] = r.eigen_iterations;
        js["aero_evaluations"] = r.aero_evaluations;
        js["linear_solves"] = r.solves;
        js["krylov_iterations"] = r.krylov_iterations;
        js["preconditioners"] = r.preconditioners;
        js["seconds"] = r.seconds;
        sc.push(js);
      }
      e["schur"] = sc;
    }
    e["seconds_flow"] = m.seconds_lfd;
    e["seconds_total"] = m.seconds_total;
    list.push(e);
  }
  j["points"] = points;
  j["machs"] = list;
  return j;
}

std::string flutter_summary(const std::string &case_name, const std::string &structure, const std::string &method,
                            const std::vector<FlutterMachResult> &machs) {
  std::ostringstream os;
  char line[256];
  os << "sdeu flutter: " << case_name << ", method " << method << "\n";
  os << structure;
  os << "V_f = U_f/(b w_alpha sqrt(mu)); k_f = w c/U on the chord; dV: change of V_f in the last k-list refinement; flow s: the steady and lfd solves\n\n";
  os << "  Mach     V_f   U_f/(b w_a)  w_f/w_a     k_f  branch  V_div        dV  flow s  total s  status\n";
  for (const auto &m : machs) {
    const bool has = !m.result.flutter.empty();
    const FlutterPoint f = has ? m.result.flutter.front() : FlutterPoint{};
    char vdiv[32] = "-", dv[32] = "-";
    if (m.result.divergence_speed_index > 0) std::snprintf(vdiv, sizeof vdiv, "%.4f", m.result.divergence_speed_index);
    if (has && m.speed_index_before_refinement > 0)
      std::snprintf(dv, sizeof dv, "%.1e", f.speed_index - m.speed_index_before_refinement);
    if (has)
      std::snprintf(line, sizeof line, "%6.3f %7.4f %12.4f %8.4f %7.4f %7d %6s %9s %7.1f %8.1f  %s%s\n", m.mach,
                    f.speed_index, f.reduced_speed, f.frequency_ratio, f.k_red, f.branch, vdiv, dv, m.seconds_lfd,
                    m.seconds_total, m.status.c_str(), f.extrapolated ? " (k_f outside the computed list)" : "");
    else
      std::snprintf(line, sizeof line, "%6.3f %7s %12s %8s %7s %7s %6s %9s %7.1f %8.1f  %s\n", m.mach, "-", "-", "-",
                    "-", "-", vdiv, dv, m.seconds_lfd, m.seconds_total,
                    m.status == "ok" ? "no flutter in the speed range" : m.status.c_str());
    os << line;
  }
  return os.str();
}

} // namespace sdeu
