#include "mesh/mode_kinematics.hpp"

#include <stdexcept>

namespace sdeu {

ModeLinearPart mode_linear_part(const MotionMode &m, int dim) {
  const int up = dim == 2 ? 1 : 2;
  ModeLinearPart l;
  switch (m.kind) {
  case ModeKind::Pitch: // x̃ = (up − up_p, −(x − x_p)): nose-up rotation about (x_p, up_p)
    l.present = true;
    l.G[0][up] = 1.0;
    l.G[up][0] = -1.0;
    l.axis[0] = m.pitch_axis;
    l.axis[up] = m.pitch_axis_up;
    break;
  case ModeKind::Flap: // ũp = −(x − x_h) aft of the hinge: a shear, G² = 0
    l.present = true;
    l.G[up][0] = -1.0;
    l.axis[0] = m.flap_hinge;
    l.region_x0 = m.flap_hinge;
    break;
  case ModeKind::Plunge:
  case ModeKind::File: break;
  }
  return l;
}

int mode_frame(const MotionMode &m) {
  switch (m.kind) {
  case ModeKind::Plunge: return 0;
  case ModeKind::Pitch: return 1;
  case ModeKind::Flap: return 2;
  case ModeKind::File: return 3;
  }
  return 3;
}

void body_point_displacement(const MotionMode &m, int dim, const double *p, double *d) {
  if (m.kind == ModeKind::File) {
    d[0] = d[1] = d[2] = 0.0;
    return;
  }
  mode_displacement(m, dim, p, d);
}

GafWeights gaf_weights(const Connectivity &conn, const std::vector<double> &X, const std::vector<MotionMode> &modes,
                       const std::vector<std::size_t> &faces) {
  const int D = conn.dim, nn = conn.face_nodes();
  const std::size_t nm = modes.size(), nf = faces.size();
  if (X.size() != 3 * conn.nodes) throw std::runtime_error("gaf_weights: coordinates of the wrong size");
  std::vector<ModeLinearPart> lin;
  for (const auto &m : modes) lin.push_back(mode_linear_part(m, D));
  // x̃_n(a_o): where mode n moves the axis of mode o
  std::vector<double> axis_disp(3 * nm * nm, 0.0);
  for (std::size_t o = 0; o < nm; ++o)
    if (lin[o].present)
      for (std::size_t n = 0; n < nm; ++n) body_point_displacement(modes[n], D, lin[o].axis, &axis_disp[3 * (nm * o + n)]);
  // each unordered pair once, from its outer mode (ties: the lower index)
  auto outer_of = [&](std::size_t o, std::size_t n) {
    const int fo = mode_frame(modes[o]), fn = mode_frame(modes[n]);
    return fo < fn || (fo == fn && o <= n);
  };

  GafWeights w;
  w.h.assign(nm, std::vector<double>(D * nf, 0.0));
  w.H.assign(nm, std::vector<std::vector<double>>(nm, std::vector<double>(D * nf, 0.0)));
  std::vector<double> disp(3 * nm);
  for (std::size_t k = 0; k < nf; ++k) {
    const Face &f = conn.faces[faces[k]];
    for (int a = 0; a < nn; ++a) {
      const double *p = &X[3 * f.node[a]];
      for (std::size_t m = 0; m < nm; ++m) {
        mode_displacement(modes[m], D, p, &disp[3 * m]);
        for (int d = 0; d < D; ++d) w.h[m][D * k + d] += disp[3 * m + d] / nn;
      }
      for (std::size_t o = 0; o < nm; ++o) {
        if (!lin[o].present || !(p[0] > lin[o].region_x0)) continue;
        for (std::size_t n = 0; n < nm; ++n) {
          if (!outer_of(o, n)) continue;
          double v[3];
          for (int c = 0; c < 3; ++c) v[c] = disp[3 * n + c] - axis_disp[3 * (nm * o + n) + c];
          for (int d = 0; d < D; ++d) {
            double Gv = 0.0;
            for (int c = 0; c < 3; ++c) Gv += lin[o].G[d][c] * v[c];
            w.H[n][o][D * k + d] += Gv / nn;
            if (n != o) w.H[o][n][D * k + d] += Gv / nn;
          }
        }
      }
    }
  }
  return w;
}

} // namespace sdeu
