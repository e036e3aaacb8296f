#include "wayword/geometry/surface_priors.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace wayword::geometry {

SurfacePriors::SurfacePriors(const PinholeCamera &rgb, const PinholeCamera &depth, const Eigen::Isometry3d &T_rgb_depth,
			     const SurfacePriorConfig &config)
	: rgb_(rgb), depth_(depth), T_rgb_depth_(T_rgb_depth), config_(config)
{
	config_.cell = std::max(1, config_.cell);
	config_.tile = std::max(2, config_.tile);
	cols_ = std::max(1, (rgb.width + config_.cell - 1) / config_.cell);
	rows_ = std::max(1, (rgb.height + config_.cell - 1) / config_.cell);
	cells_.resize(static_cast<std::size_t>(cols_ * rows_));
	votes_.resize(cells_.size());
}

const SurfaceCell &SurfacePriors::at(float u, float v) const
{
	const int col = std::clamp(static_cast<int>(u) / config_.cell, 0, cols_ - 1);
	const int row = std::clamp(static_cast<int>(v) / config_.cell, 0, rows_ - 1);
	return cell(col, row);
}

void SurfacePriors::update(const DepthImageView &depth, const Eigen::Vector3d &down_rgb)
{
	std::fill(cells_.begin(), cells_.end(), SurfaceCell{});
	std::fill(votes_.begin(), votes_.end(), std::int16_t{0});
	stats_ = {};
	if (!depth.pixels || depth.width != depth_.width || depth.height != depth_.height || down_rgb.squaredNorm() < 1e-12)
		return;
	const Eigen::Vector3d down = down_rgb.normalized();
	/* Vertical: the normal is within max_tilt of horizontal, |n . down| <= sin(max_tilt). */
	const double maxDot = std::sin(config_.max_tilt_deg * 3.14159265358979323846 / 180.0);
	const Eigen::Matrix3d R = T_rgb_depth_.rotation();
	const Eigen::Vector3d t = T_rgb_depth_.translation();
	const double inverseScale = 1.0 / depth.scale;
	const int T = std::max(2, config_.tile);
	for (int ty = 0; ty < depth.height; ty += T)
		for (int tx = 0; tx < depth.width; tx += T) {
			const int x1 = std::min(depth.width, tx + T), y1 = std::min(depth.height, ty + T);
			/* Calls visit(u, v, z) for each reading of the tile within the depth range. */
			auto forEachReading = [&](auto &&visit) {
				for (int v = ty; v < y1; ++v) {
					const std::uint16_t *row = depth.pixels + static_cast<std::size_t>(v) * static_cast<std::size_t>(depth.width);
					for (int u = tx; u < x1; ++u) {
						const double z = row[u] * inverseScale;
						if (row[u] != 0 && z >= config_.min_depth && z <= config_.max_depth)
							visit(u, v, z);
					}
				}
			};
			auto ray = [&](int u, int v) { return Eigen::Vector3d((u - depth_.cx) / depth_.fx, (v - depth_.cy) / depth_.fy, 1.0); };
			/* Normal equations of w = 1/z = a x + b y + c over the tile's readings. */
			Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
			Eigen::Vector3d B = Eigen::Vector3d::Zero();
			int readings = 0;
			forEachReading([&](int u, int v, double z) {
				const Eigen::Vector3d q = ray(u, v);
				A += q * q.transpose();
				B += q / z;
				++readings;
			});
			bool planar = false, upright = false;
			if (readings >= config_.min_readings && std::abs(A.determinant()) > 1e-18) {
				const Eigen::Vector3d n = A.ldlt().solve(B); /* (a, b, c): the plane n . P = 1, depth frame */
				double squared = 0.0, mean = 0.0;
				forEachReading([&](int u, int v, double z) {
					const double r = 1.0 / z - n.dot(ray(u, v));
					squared += r * r;
					mean += 1.0 / z;
				});
				mean /= readings;
				planar = std::sqrt(squared / readings) <= config_.max_residual * mean && n.squaredNorm() > 1e-18;
				if (planar) {
					++stats_.normals;
					upright = std::abs((R * n).dot(down)) <= maxDot * n.norm();
				}
			}
			/* Every reading of the tile votes for the RGB cell it lands in. */
			forEachReading([&](int u, int v, double z) {
				const Eigen::Vector3d p_rgb = R * (z * ray(u, v)) + t;
				if (p_rgb.z() <= 1e-6)
					return;
				const Eigen::Vector2d pixel = rgb_.project(p_rgb);
				if (!rgb_.inside(pixel))
					return;
				const int col = std::clamp(static_cast<int>(pixel.x() + 0.5) / config_.cell, 0, cols_ - 1);
				const int cellRow = std::clamp(static_cast<int>(pixel.y() + 0.5) / config_.cell, 0, rows_ - 1);
				const std::size_t index = static_cast<std::size_t>(cellRow * cols_ + col);
				SurfaceCell &c = cells_[index];
				const float depthRgb = static_cast<float>(p_rgb.z());
				if (c.depth == 0.0f || depthRgb < c.depth)
					c.depth = depthRgb;
				if (!planar)
					return;
				std::int16_t &vote = votes_[index];
				if (upright && vote < std::numeric_limits<std::int16_t>::max())
					++vote;
				else if (!upright && vote > std::numeric_limits<std::int16_t>::min())
					--vote;
				c.state = SurfaceCell::State::kOther; /* settled below from the votes */
			});
		}
	for (std::size_t i = 0; i < cells_.size(); ++i) {
		SurfaceCell &c = cells_[i];
		if (c.state == SurfaceCell::State::kUnknown)
			continue;
		c.state = votes_[i] > 0 ? SurfaceCell::State::kVertical : SurfaceCell::State::kOther;
		(c.state == SurfaceCell::State::kVertical ? stats_.cells_vertical : stats_.cells_other)++;
	}
}

} /* namespace wayword::geometry */
