#pragma once
/// The wear update of the master plate (docs/wear-study.md#the-procedure): its vertices moved
/// by the facets' losses, with its checks (volume, folded facets), and regularisation. The plate
/// itself and what is made from it (the ring, the plate file, profiles) are scene/plate.hpp's.
#include <millsim/export.hpp>
#include <millsim/app/scene/plate.hpp>
#include <millsim/plugin.hpp>
#include <millsim/scene.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace millsim {

/// A wear update or a smoother broke the liner (an inverted facet, a vertex moved towards the
/// axis, a volume that does not add up): the study stops with this message.
class MILLSIM_API GeometryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MILLSIM_API WearUpdate {
  int increments = 1;         ///< the update's equal parts (each at most a quarter of a facet's shortest edge)
  double predicted_m3 = 0.0;  ///< sum of facet loss x area (per increment, the area it starts from)
  double removed_m3 = 0.0;    ///< volume_between(before, after)
  double max_move_m = 0.0;    ///< largest vertex displacement
  std::vector<double> vertex_move;  ///< m, per vertex, along its normal
  std::size_t folded_facets = 0;    ///< facets folded over the plate after the update, before smoothing (D55)
};

/// docs/wear-study.md#the-procedure, step 4: each vertex moves along its outward normal so that the facets round it
/// (across plate edges) recede along their own normals by their area-weighted mean loss (in the
/// least-squares sense: a vertex at a bend moves a little farther than the loss), in equal
/// increments of at most a quarter of a facet's shortest edge, normals and areas taken anew for
/// each (D52). `facet_loss` (m, >= 0) per facet of the plate.
/// Throws GeometryError when a vertex moved towards the axis or off to infinity, or the removed
/// volume differs from the predicted by more than `volume_tolerance` (relative). Facets folded
/// by the update are counted, not refused: the smoother may unfold them, and the surface the
/// DEM gets is checked with worn_surface_problem (D55).
MILLSIM_API WearUpdate apply_wear(PlateSurface& plate, const std::vector<double>& facet_loss,
                                  double volume_tolerance = 0.01);

/// "" or the message when the volume between the surfaces differs from the losses' by more than
/// `tolerance` (relative): the update's volume check.
MILLSIM_API std::string volume_problem(double removed_m3, double predicted_m3, double tolerance = 0.01);

/// The regularisation of docs/wear-study.md#the-procedure, step 5: twins (the same point on opposite plate edges, and on the two
/// ends when periodic) set to their mean, put back on their edge planes (angle 0 and the sector,
/// at their distance from the axis), lateral vertices back on y_low and y_high.
MILLSIM_API void regularise(PlateSurface& plate);

/// "" or what is wrong with `after` against `before` (same triangles): a facet inverted or folded
/// (its triangle in (angle, y) changed orientation or collapsed: the surface is no longer a
/// single sheet over the plate, so it may intersect itself), or a non-finite vertex.
MILLSIM_API std::string surface_problem(const PlateSurface& before, const PlateSurface& after);

/// surface_problem of a worn (updated, smoothed, regularised) plate against its start, with the
/// losses round the first folded facet and over the plate when one folded: why it folded.
MILLSIM_API std::string worn_surface_problem(const PlateSurface& start, const PlateSurface& worn,
                                             const std::vector<double>& loss);

/// docs/wear-study.md#the-procedure, step 5: the updated plate (`update` of `start` by `loss`)
/// smoothed by `smoother` (named `smoother_name` in messages), regularised, and checked: no facet
/// folded (worn_surface_problem), and the volume between `start` and the result within 0.1 % of
/// what the update removed (a smoother keeps the plate's metal) and within `volume_tolerance`
/// (relative) of the losses'. Returns that volume, m^3 per plate. Throws GeometryError naming the
/// smoother otherwise.
MILLSIM_API double smooth_worn_plate(PlateSurface& plate, const PlateSurface& start, const std::vector<double>& loss,
                                     const WearUpdate& update, Smoother& smoother, const std::string& smoother_name,
                                     double volume_tolerance = 0.01);

}  // namespace millsim
