// The paper's analysis of a tumbler state (Sec. III): the axial segregation index of eq. (1),
// axial concentration profiles by exact intersection with planes x = const, and the bed's free
// surface, dynamic angle of repose, flowing-layer thickness, radial segregation and wall slip.
// Only free particles count (species kSmall, kLarge); the rough wall's fixed particles do not.
#pragma once

#include <vector>

#include "dem/engine/particles.hpp"

namespace dem {

// I = (1/R) (Σ_L |x| v / Σ_L v − Σ_S |x| v / Σ_S v); > 0 is LSL, < 0 is SLS (paper eq. 1).
double segregation_index(const Particles& p, double R);

// Volume concentration of each species in the plane x = x_k: each particle contributes the exact
// area π(r² − (x_i − x_k)²) of its circle of intersection. Planes with no solid get NaN.
struct AxialProfile {
  std::vector<double> x, c_small, c_large, solid_area;
};
AxialProfile axial_profile(const Particles& p, const std::vector<double>& planes);
std::vector<double> uniform_planes(double x_min, double x_max, int n);

// The free surface of a bed rotating about +x is close to the plane z = z0 + y tan β (the
// tumbler's rotation tilts it in the y–z plane). Fitted to the top of the bed in slices of y:
// per slice, the mean of (z + r) over its three highest particles, |x| < R/2.
struct FreeSurface {
  double z0 = 0.0;          // height at y = 0 [m]
  double angle_deg = 0.0;   // dynamic angle of repose β, signed (> 0: rises towards +y)
  bool valid = false;
  Vec3 normal() const;      // unit, pointing out of the bed
  Vec3 downhill() const;    // unit, in the y–z plane, along the surface, pointing down
  double depth(const Vec3& q) const;  // distance below the surface (< 0 above it)
};
FreeSurface fit_free_surface(const Particles& p, double R);

// Bulk fill of a sphere of radius R below a horizontal surface at height h: (1 + η)²(2 − η)/4.
double fill_below(double h, double R);

// The bed's bulk surface: the plane parallel to `s` (a Gibbs dividing surface) below which the
// bed, at the solid fraction φ_b of its interior, would hold the solid that a column through the
// middle of the bed holds: the check that the fitted surface, which runs along the tops of the
// highest particles, measures the bed's fill. For a lattice of layers the two coincide; on six
// settled random beds of 2 + 4 mm at R = 2.5 cm the bulk surface lay −0.16 ± 0.21 mm below it
// (sd 0.53 mm, the estimate's noise from its narrow column: docs/tumbler-scene.md). Column: |x| < R/4, |u| < a quarter of the surface's
// half chord (u along the surface); particles counted by their centres, their volumes cut
// exactly by depth; φ_b from depths d_max to 3 d_max below the fitted surface. Not valid (z0 =
// the fitted one) when that window does not fit d_max/2 inside the tumbler (2 + 4 mm: below
// f = 0.15 at R = 3.5 cm, 0.26 at 2.5 cm).
struct BulkSurface {
  double z0 = 0.0;              // height at y = 0 [m]
  double shift = 0.0;           // its distance below the fitted surface, along the normal [m]
  double solid_fraction = 0.0;  // φ_b
  bool valid = false;
};
BulkSurface bulk_surface(const Particles& p, const FreeSurface& s, double R);

// Depth (along the surface normal, at the centre x ≈ 0, y ≈ 0) where the mean downhill velocity
// changes sign: the flowing layer over the bed in solid-body rotation. NaN if not found.
double flowing_layer_thickness(const Particles& p, const FreeSurface& s, double bin);
// Mean downhill speed of the top layer (depth < one large diameter) near the centre.
double surface_velocity(const Particles& p, const FreeSurface& s, double layer);

// The large particles' volume share among the particles whose top reaches within `layer` of the
// free surface (those seen at the surface), over their share in the whole bed. Not a measure of
// radial segregation: it is biased by size (a large particle's top reaches the layer from deeper
// than a small one's), and a settled, mixed bed reads 1.5-1.6 (tests/scene). Still recorded as the
// series radial_segregation, so that runs begun before core_segregation (ea84a55) keep it.
double radial_segregation(const Particles& p, const FreeSurface& s, double layer);

// Radial segregation in the cross-section (the measure the runs decide by): small particles
// gather in the core of the circulation, large ones around it, at the surface and the
// periphery. The two species' volume-weighted mean distances from the bed's centroid axis (the
// line through the centroid along x, distances in the y–z plane), their difference over the
// mean of all: 0 for a mixed bed (slightly below, since a large centre keeps farther from the
// boundaries), > 0 when the small particles form the core.
double core_segregation(const Particles& p);

// Mean angular velocity about x of the particles within `layer` of the wall (radius R) and more
// than 2·layer below the free surface (the bed in solid-body rotation), over ω: 1 for no slip,
// well below 1 when the bed slips against the wall.
double wall_corotation(const Particles& p, const FreeSurface& s, double R, double layer, double omega);
// The same over the whole bed below the flowing layer (more than 2·layer below the surface,
// farther than 0.3 R from the axis): about 1 when the bed turns with the tumbler, and well below
// when the bed as a whole slips (the paper's excluded cases).
double bed_corotation(const Particles& p, const FreeSurface& s, double R, double layer, double omega);

// The paper's excluded "slip of the particle bed with respect to the tumbler": the outer layer
// (wall_corotation) turns at less than half the wall's rate, so contacts with the wall mostly
// slide. Measured at R = 3.5 cm with continuous flow: 0.91 against a rough (interlocking) wall,
// 0.79 against the smooth one; the bed value (0.76 for both) measures creep below the flowing
// layer, not slip, and is not used (docs/tumbler-scene.md).
inline constexpr double kSlipThreshold = 0.5;
inline bool bed_slips(double wall_corotation) { return wall_corotation < kSlipThreshold; }

// Slumping (avalanches instead of continuous flow): the surface speed drops below a fifth of its
// mean in more than a tenth of the samples (NaN samples, where no surface was found, count as
// neither).
bool flow_slumps(const std::vector<double>& surface_speed);

}  // namespace dem
