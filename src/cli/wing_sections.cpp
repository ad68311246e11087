#include "cli/wing_sections.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "cli/options.hpp"
#include "jacobian/section_load_tangent.hpp"
#include "mesh/geometry.hpp"
#include "mesh/mode_kinematics.hpp"

namespace sdeu {

PetscErrorCode read_wing_stations(MPI_Comm comm, int dim, WingStations *stations) {
  std::vector<double> *eta = &stations->eta;
  PetscFunctionBeginUser;
  eta->clear();
  if (dim == 3) *eta = {0.325, 0.65};
  stations->given = opt::has("-wing_stations");
  if (!stations->given) PetscFunctionReturn(0);
  PetscCheck(dim == 3, comm, PETSC_ERR_USER_INPUT,
             "-wing_stations: the grid is 2D; spanwise sections need a 3D (wing) grid");
  std::vector<std::string> words;
  PetscCall(opt::get_string_list("-wing_stations", &words));
  if (words.size() == 1 && words[0] == "none") {
    eta->clear();
    PetscFunctionReturn(0);
  }
  PetscCall(opt::get_real_list("-wing_stations", eta, 0.0, 1.0));
  PetscCheck(!eta->empty(), comm, PETSC_ERR_USER_INPUT, "-wing_stations: give fractions y/s in [0, 1] or none");
  PetscFunctionReturn(0);
}

const char *const kSectionConventions =
    "section loads per unit span and local chord from the wall c_p along the cut y = y_root + eta (y_tip - y_root); "
    "cl normal and cd parallel to the free stream; cm nose-up about the point at x/c = moment_axis of the local "
    "chord line (LE: the cut point farthest from the TE, TE: the cut point of largest x)";

WingSurface make_wing_surface(const Connectivity &conn, const std::vector<double> &X,
                              const std::vector<SurfacePoint<double>> &sp, const WingStations &stations,
                              std::vector<double> *cp) {
  WingSurface w;
  if (cp) cp->clear();
  for (const auto &pt : sp) {
    w.faces.push_back(pt.face);
    w.centre.push_back({pt.x, pt.y, pt.z});
    w.upper.push_back(face_area_vector(conn, conn.faces[pt.face], X.data())[2] < 0.0);
    if (cp) cp->push_back(pt.cp);
  }
  for (double eta : stations.eta) {
    try {
      w.sections.push_back(cut_wing_section(conn, X, w.faces, eta));
    } catch (const std::runtime_error &e) {
      if (stations.given) throw;
      std::fprintf(stderr, "sdeu: note: no wing section at the default station y/s = %g: %s\n", eta, e.what());
    }
  }
  return w;
}

std::vector<std::string> section_cp_columns(bool harmonic) {
  if (harmonic) return {"eta", "x_c", "x", "z", "upper", "cp_mean", "cp_re", "cp_im"};
  return {"eta", "x_c", "x", "z", "upper", "cp"};
}

std::vector<std::vector<double>> section_cp_rows(const WingSurface &w, const std::vector<double> &X,
                                                 const std::vector<double> &cp,
                                                 const std::vector<std::complex<double>> *cp1) {
  std::vector<std::vector<double>> out;
  for (const WingSection &s : w.sections) {
    std::vector<std::vector<double>> rows;
    for (const SectionSegment &seg : s.segments) {
      double p0[3], p1[3];
      edge_point(X.data(), seg.p0, p0);
      edge_point(X.data(), seg.p1, p1);
      const double xm = 0.5 * (p0[0] + p1[0]), zm = 0.5 * (p0[2] + p1[2]);
      std::vector<double> r = {s.eta, chord_fraction(s, xm, zm), xm, zm, seg.upper ? 1.0 : 0.0, cp[seg.wall]};
      if (cp1) r.push_back((*cp1)[seg.wall].real()), r.push_back((*cp1)[seg.wall].imag());
      rows.push_back(r);
    }
    std::sort(rows.begin(), rows.end(), [](const auto &a, const auto &b) {
      return a[4] != b[4] ? a[4] < b[4] : a[1] < b[1];
    });
    out.insert(out.end(), rows.begin(), rows.end());
  }
  return out;
}

std::vector<std::string> surface_cp_columns(bool harmonic) {
  if (harmonic) return {"x", "y", "z", "upper", "cp_mean", "cp_re", "cp_im"};
  return {"x", "y", "z", "upper", "cp"};
}

std::vector<std::vector<double>> surface_cp_rows(const WingSurface &w, const std::vector<double> &cp,
                                                 const std::vector<std::complex<double>> *cp1) {
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < w.faces.size(); ++k) {
    std::vector<double> r = {w.centre[k][0], w.centre[k][1], w.centre[k][2], w.upper[k] ? 1.0 : 0.0, cp[k]};
    if (cp1) r.push_back((*cp1)[k].real()), r.push_back((*cp1)[k].imag());
    rows.push_back(r);
  }
  return rows;
}

namespace {

Json geometry_json(const WingSection &s, double moment_axis) {
  Json j = Json::object();
  j["eta"] = s.eta;
  j["y"] = s.y;
  j["chord"] = s.chord;
  j["x_le"] = s.x_le;
  j["z_le"] = s.z_le;
  j["x_te"] = s.x_te;
  j["z_te"] = s.z_te;
  j["twist_deg"] = s.twist_deg;
  const auto r = section_reference_point(s, moment_axis);
  j["x_moment_reference"] = r[0];
  j["z_moment_reference"] = r[2];
  j["segments"] = (unsigned long)s.segments.size();
  return j;
}

} // namespace

Json section_geometry_json(const WingSurface &w, double moment_axis) {
  Json a = Json::array();
  for (const WingSection &s : w.sections) a.push(geometry_json(s, moment_axis));
  return a;
}

Json steady_sections_json(const WingSurface &w, const std::vector<double> &X, const std::vector<double> &cp,
                          double alpha, double moment_axis) {
  Json a = Json::array();
  for (const WingSection &s : w.sections) {
    const auto r = section_reference_point(s, moment_axis);
    const double ref[2] = {r[0], r[2]};
    const SectionLoads<double> L = section_loads<double>(s, X.data(), cp, alpha, ref);
    Json j = geometry_json(s, moment_axis);
    j["cl"] = L.cl;
    j["cd"] = L.cd;
    j["cm"] = L.cm;
    a.push(j);
  }
  return a;
}

Json lfd_sections_json(const WingSurface &w, const std::vector<double> &X, const std::vector<double> &dX,
                       const MotionMode &mode, const std::vector<double> &cp,
                       const std::vector<std::complex<double>> &cp1, double alpha, double moment_axis) {
  if (cp.size() != w.faces.size() || cp1.size() != w.faces.size())
    throw std::runtime_error("lfd sections: c_p not on this grid's wall faces");
  Json a = Json::array();
  for (const WingSection &s : w.sections) {
    const auto r = section_reference_point(s, moment_axis);
    double dref[3];
    body_point_displacement(mode, 3, r.data(), dref);
    const auto L = section_load_harmonic(s, X, dX, dref, cp, cp1, alpha, moment_axis);
    Json j = Json::object();
    j["eta"] = s.eta;
    j["cl"] = Json::pair(L.cl.real(), L.cl.imag());
    j["cd"] = Json::pair(L.cd.real(), L.cd.imag());
    j["cm"] = Json::pair(L.cm.real(), L.cm.imag());
    a.push(j);
  }
  return a;
}

} // namespace sdeu
