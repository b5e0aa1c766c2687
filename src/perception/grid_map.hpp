#pragma once
/// A 2.5D grid map: named layers over one geometry in frame B (grid_map style, Eigen only).
///
/// Geometry: a regular grid centred on the origin of B, cell size α, covering ±l_x in x and
/// ±l_y in y. The cell counts are odd, n = 2·round(l/α) + 1, so one cell is centred on the robot
/// and odd kernels are symmetric about it; the map therefore reaches ±(l + α/2). Cell (i, j)
/// has its centre at x = (i − c_x)·α, y = (j − c_y)·α with c = (n − 1)/2; i grows forward (+x),
/// j grows to the left (+y).
///
/// Cells without data hold NaN in every height layer. The masked max of Eq. 5 (layer
/// kMaskedDilation) holds −∞ where no masked cell lies in the window. Mask layers hold 0 or 1
/// (never NaN: no data is "not masked").

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string_view>

#include "core/frames.hpp"

namespace crawlbench::perception {

/// The layers of Kanazawa et al. 2025 §4.2 (Fig. 5), in the order they are computed.
enum class Layer : int {
  kElevation = 0,   ///< h_elev: upper envelope of the dilated cloud (Eq. 1), m
  kMedian,          ///< h_med: median of h_elev, m
  kGauss1,          ///< h_gau1: Gauss_{2k2+1,σ1}(h_elev) (Eq. 2), m
  kGauss2,          ///< h_gau2: Gauss_{k2,σ2}(h_elev) (Eq. 3), m
  kGaussDiff,       ///< h_d_gau = h_gau2 − h_gau1, m
  kEdgeMask,        ///< h_m_dil: 1 where h_d_gau > d_th_ref (Eq. 4)
  kMaskedDilation,  ///< h̃: Dilate_{k_dx,k_dy}(h_m_dil·h_med), −∞ outside the mask (Eq. 5), m
  kDilated,         ///< h_dil = max(h̃, h_med) (Eq. 7), m
  kReference,       ///< h_ref = Gauss_{k_refx,k_refy,σ_ref}(h_dil) (Eq. 8), m
  kReferenceDiff,   ///< h_d_ref = |h_ref − h_med| (Eq. 9), m
  kTraversalMask,   ///< h_m_trav: 1 where h_d_ref > d_th_trav (Eq. 10)
  kCount
};

inline constexpr int kLayerCount = static_cast<int>(Layer::kCount);

/// Every layer, in computation order.
inline constexpr std::array<Layer, kLayerCount> kAllLayers = {
    Layer::kElevation, Layer::kMedian,        Layer::kGauss1,         Layer::kGauss2,
    Layer::kGaussDiff, Layer::kEdgeMask,      Layer::kMaskedDilation, Layer::kDilated,
    Layer::kReference, Layer::kReferenceDiff, Layer::kTraversalMask};

/// The paper's symbol of a layer ("h_elev", "h_med", ..., "h_tilde" for h̃).
std::string_view layer_name(Layer layer);
/// The layer with that name, if any.
std::optional<Layer> layer_from_name(std::string_view name);
/// True for the 0/1 mask layers.
bool is_mask_layer(Layer layer);

/// Cell values of one layer: (n_x × n_y), index (i, j) as in the file comment.
using LayerData = Eigen::ArrayXXd;

inline constexpr double kNoData = std::numeric_limits<double>::quiet_NaN();

/// The grid's geometry. Immutable once made.
class GridGeometry {
 public:
  /// half_length_x_m = l_x > 0, half_length_y_m = l_y > 0, resolution_m = α > 0.
  GridGeometry(double half_length_x_m, double half_length_y_m, double resolution_m);

  int size_x() const { return n_x_; }
  int size_y() const { return n_y_; }
  double resolution() const { return resolution_; }
  /// Centre of cell (i, j) in B (x, y), m.
  core::Vec2 cell_center(int i, int j) const {
    return {(i - c_x_) * resolution_, (j - c_y_) * resolution_};
  }
  double cell_x(int i) const { return (i - c_x_) * resolution_; }
  double cell_y(int j) const { return (j - c_y_) * resolution_; }
  /// Index of the cell whose footprint holds coordinate x (y), possibly outside [0, n).
  int index_x(double x) const { return static_cast<int>(std::floor(x / resolution_ + 0.5)) + c_x_; }
  int index_y(double y) const { return static_cast<int>(std::floor(y / resolution_ + 0.5)) + c_y_; }
  bool contains_index(int i, int j) const { return i >= 0 && i < n_x_ && j >= 0 && j < n_y_; }
  /// The cell holding the point (x, y) of B, or nullopt outside the map.
  std::optional<Eigen::Array2i> index_of(double x, double y) const;

 private:
  int n_x_;
  int n_y_;
  int c_x_;
  int c_y_;
  double resolution_;
};

/// All layers of one map, over one geometry. Per control tick, made by build_map().
class GridMap {
 public:
  explicit GridMap(const GridGeometry& geometry);

  const GridGeometry& geometry() const { return geometry_; }
  const LayerData& layer(Layer layer) const { return layers_[static_cast<int>(layer)]; }
  LayerData& layer(Layer layer) { return layers_[static_cast<int>(layer)]; }

  /// Value of the cell holding (x, y) in B (nearest cell), or nullopt outside the map or when
  /// the cell has no data (NaN or −∞).
  std::optional<double> at(Layer layer, double x, double y) const;

  /// Bilinear interpolation between the four cell centres around (x, y), weighting only the
  /// cells with data (renormalised). Outside the outermost centres the edge cells are used.
  /// nullopt when none of the four has data or (x, y) is outside the map.
  std::optional<double> interpolate(Layer layer, double x, double y) const;

 private:
  GridGeometry geometry_;
  std::array<LayerData, kLayerCount> layers_;
};

}  // namespace crawlbench::perception
