#include "perception/grid_map.hpp"

#include <stdexcept>
#include <string>

namespace crawlbench::perception {

namespace {
constexpr std::array<std::string_view, kLayerCount> kLayerNames = {
    "h_elev",  "h_med", "h_gau1", "h_gau2",  "h_d_gau", "h_m_dil",
    "h_tilde", "h_dil", "h_ref",  "h_d_ref", "h_m_trav"};
}  // namespace

std::string_view layer_name(Layer layer) { return kLayerNames.at(static_cast<size_t>(layer)); }

std::optional<Layer> layer_from_name(std::string_view name) {
  for (Layer layer : kAllLayers) {
    if (layer_name(layer) == name) return layer;
  }
  return std::nullopt;
}

bool is_mask_layer(Layer layer) {
  return layer == Layer::kEdgeMask || layer == Layer::kTraversalMask;
}

GridGeometry::GridGeometry(double half_length_x_m, double half_length_y_m, double resolution_m)
    : resolution_(resolution_m) {
  if (!(resolution_m > 0.0) || !(half_length_x_m > 0.0) || !(half_length_y_m > 0.0)) {
    throw std::invalid_argument("GridGeometry: extents and resolution must be > 0");
  }
  c_x_ = static_cast<int>(std::lround(half_length_x_m / resolution_m));
  c_y_ = static_cast<int>(std::lround(half_length_y_m / resolution_m));
  n_x_ = 2 * c_x_ + 1;
  n_y_ = 2 * c_y_ + 1;
}

std::optional<Eigen::Array2i> GridGeometry::index_of(double x, double y) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return std::nullopt;
  const int i = index_x(x);
  const int j = index_y(y);
  if (!contains_index(i, j)) return std::nullopt;
  return Eigen::Array2i(i, j);
}

GridMap::GridMap(const GridGeometry& geometry) : geometry_(geometry) {
  for (LayerData& data : layers_) {
    data = LayerData::Constant(geometry_.size_x(), geometry_.size_y(), kNoData);
  }
}

std::optional<double> GridMap::at(Layer which, double x, double y) const {
  const auto index = geometry_.index_of(x, y);
  if (!index) return std::nullopt;
  const double value = layer(which)((*index)(0), (*index)(1));
  if (!std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<double> GridMap::interpolate(Layer which, double x, double y) const {
  if (!geometry_.index_of(x, y)) return std::nullopt;
  const double a = geometry_.resolution();
  // Continuous index: cell centres at integers.
  const double u = x / a + (geometry_.size_x() - 1) / 2.0;
  const double v = y / a + (geometry_.size_y() - 1) / 2.0;
  const int i0 = static_cast<int>(std::floor(u));
  const int j0 = static_cast<int>(std::floor(v));
  const double fu = u - i0;
  const double fv = v - j0;
  const LayerData& data = layer(which);
  double sum = 0.0;
  double weight = 0.0;
  for (int di = 0; di <= 1; ++di) {
    for (int dj = 0; dj <= 1; ++dj) {
      const int i = std::clamp(i0 + di, 0, geometry_.size_x() - 1);
      const int j = std::clamp(j0 + dj, 0, geometry_.size_y() - 1);
      const double w = (di ? fu : 1.0 - fu) * (dj ? fv : 1.0 - fv);
      const double value = data(i, j);
      if (w > 0.0 && std::isfinite(value)) {
        sum += w * value;
        weight += w;
      }
    }
  }
  if (weight <= 0.0) return std::nullopt;
  return sum / weight;
}

}  // namespace crawlbench::perception
