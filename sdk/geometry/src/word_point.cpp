#include "wayword/geometry/word_point.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace wayword::geometry {

namespace {

double cross2(const Eigen::Vector2d &a, const Eigen::Vector2d &b) { return a.x() * b.y() - a.y() * b.x(); }

/*
 * Inside a convex quad given in either winding order: on no edge's other side. Its
 * edges are taken once, since the plane fit tests every depth reading near a word
 * against one quad; a point stops at the first edge that disagrees.
 */
class ConvexQuad
{
public:
	explicit ConvexQuad(const Eigen::Vector2d *corners)
	{
		for (int i = 0; i < 4; ++i) {
			const Eigen::Vector2d edge = corners[(i + 1) % 4] - corners[i];
			x_[i] = corners[i].x(), y_[i] = corners[i].y(), ex_[i] = edge.x(), ey_[i] = edge.y();
		}
	}
	bool contains(double px, double py) const
	{
		bool positive = false, negative = false;
		for (int i = 0; i < 4; ++i) {
			const double c = ex_[i] * (py - y_[i]) - ey_[i] * (px - x_[i]);
			positive = positive || c > 0.0;
			negative = negative || c < 0.0;
			if (positive && negative)
				return false;
		}
		return true;
	}

private:
	double x_[4], y_[4], ex_[4], ey_[4];
};

double medianOf(double *values, int count)
{
	const int middle = count / 2;
	std::nth_element(values, values + middle, values + count);
	return values[middle];
}

} /* namespace */

const char *wordPointOutcomeName(WordPointOutcome outcome)
{
	switch (outcome) {
	case WordPointOutcome::kOk: return "ok";
	case WordPointOutcome::kNoDepth: return "no depth";
	case WordPointOutcome::kDepthEdge: return "depth edge";
	case WordPointOutcome::kBadQuad: return "bad quad";
	}
	return "?";
}

WordPointEstimator::WordPointEstimator(const PinholeCamera &rgb, const PinholeCamera &depth, const Eigen::Isometry3d &T_rgb_depth,
				       const WordPointConfig &config)
	: rgb_(rgb), depth_(depth), T_rgb_depth_(T_rgb_depth), T_depth_rgb_(T_rgb_depth.inverse()), config_(config),
	  points_(new Eigen::Vector3d[static_cast<std::size_t>(std::max(1, config.max_samples))]),
	  scratch_(new double[static_cast<std::size_t>(std::max(1, config.max_samples))])
{
}

WordPointOutcome WordPointEstimator::estimate(const float *quad, const DepthImageView &depth, WordPoint &out)
{
	Eigen::Vector2d corners[4];
	for (int i = 0; i < 4; ++i)
		corners[i] = {quad[2 * i], quad[2 * i + 1]};
	/* The perspective centre: where the diagonals cross. */
	const Eigen::Vector2d d1 = corners[2] - corners[0], d2 = corners[3] - corners[1];
	const double denominator = cross2(d1, d2);
	const Eigen::Vector2d middle = corners[0] + 0.5 * d1;
	if (std::abs(denominator) < 1e-9 || !ConvexQuad(corners).contains(middle.x(), middle.y()))
		return WordPointOutcome::kBadQuad;
	const double s = cross2(corners[1] - corners[0], d2) / denominator;
	const Eigen::Vector2d centre = corners[0] + s * d1;
	Eigen::Vector2d inner[4];
	for (int i = 0; i < 4; ++i)
		inner[i] = centre + config_.inner_fraction * (corners[i] - centre);
	if (!depth.pixels || depth.width != depth_.width || depth.height != depth_.height)
		return WordPointOutcome::kNoDepth;

	/*
	 * The depth pixels that can see the quad lie between its corners' rays at min and
	 * max depth. Each reading is tested against the inner quad in the RGB camera's
	 * undistorted image plane: its corners are undistorted once, and a reading needs
	 * one division there instead of the lens model (at a word's scale the distorted
	 * quad's edges are straight to far under a pixel).
	 */
	Eigen::Vector2d innerNormalized[4];
	double umin = 1e18, vmin = 1e18, umax = -1e18, vmax = -1e18;
	for (int i = 0; i < 4; ++i) {
		const Eigen::Vector2d n = rgb_.undistortPixel(inner[i]);
		innerNormalized[i] = n;
		for (const double z : {config_.min_depth, config_.max_depth}) {
			const Eigen::Vector3d p_depth = T_depth_rgb_ * Eigen::Vector3d(n.x() * z, n.y() * z, z);
			if (p_depth.z() <= 1e-6)
				continue;
			const double u = depth_.fx * p_depth.x() / p_depth.z() + depth_.cx;
			const double v = depth_.fy * p_depth.y() / p_depth.z() + depth_.cy;
			umin = std::min(umin, u), umax = std::max(umax, u), vmin = std::min(vmin, v), vmax = std::max(vmax, v);
		}
	}
	const int u0 = std::max(0, static_cast<int>(std::floor(umin))), u1 = std::min(depth.width - 1, static_cast<int>(std::ceil(umax)));
	const int v0 = std::max(0, static_cast<int>(std::floor(vmin))), v1 = std::min(depth.height - 1, static_cast<int>(std::ceil(vmax)));

	const Eigen::Matrix3d R = T_rgb_depth_.rotation();
	const Eigen::Vector3d t = T_rgb_depth_.translation();
	const ConvexQuad innerQuad(innerNormalized);
	const double inverseFx = 1.0 / depth_.fx, inverseFy = 1.0 / depth_.fy, inverseScale = 1.0 / depth.scale;
	int stride = 1;
	if (config_.max_visits > 0 && u1 >= u0 && v1 >= v0) {
		const double area = static_cast<double>(u1 - u0 + 1) * static_cast<double>(v1 - v0 + 1);
		stride = std::max(1, static_cast<int>(std::ceil(std::sqrt(area / config_.max_visits))));
	}
	/* The grid is centred on the region, so its samples cover the region evenly. */
	const int uFirst = u0 + ((u1 - u0) % stride) / 2, vFirst = v0 + ((v1 - v0) % stride) / 2;
	int count = 0;
	for (int v = vFirst; v <= v1 && count < config_.max_samples; v += stride) {
		const std::uint16_t *row = depth.pixels + static_cast<std::size_t>(v) * static_cast<std::size_t>(depth.width);
		const double y = (v - depth_.cy) * inverseFy;
		for (int u = uFirst; u <= u1 && count < config_.max_samples; u += stride) {
			if (row[u] == 0)
				continue;
			const double z = row[u] * inverseScale;
			if (z < config_.min_depth || z > config_.max_depth)
				continue;
			const Eigen::Vector3d p_rgb = R * Eigen::Vector3d((u - depth_.cx) * inverseFx * z, y * z, z) + t;
			if (p_rgb.z() <= 0.0)
				continue;
			const double toPlane = 1.0 / p_rgb.z();
			if (!innerQuad.contains(p_rgb.x() * toPlane, p_rgb.y() * toPlane))
				continue;
			points_[static_cast<std::size_t>(count)] = p_rgb;
			scratch_[static_cast<std::size_t>(count)] = p_rgb.z();
			++count;
		}
	}
	if (count < config_.min_samples)
		return WordPointOutcome::kNoDepth;

	const double median = medianOf(scratch_.get(), count);
	for (int i = 0; i < count; ++i)
		scratch_[static_cast<std::size_t>(i)] = std::abs(points_[static_cast<std::size_t>(i)].z() - median);
	const double spread = medianOf(scratch_.get(), count);
	if (spread > config_.max_relative_spread * median)
		return WordPointOutcome::kDepthEdge;

	/* A plane through the readings near the median (moments, then the smallest eigenvector). */
	const double keep = 3.0 * spread + 0.02 + 0.01 * median;
	Eigen::Vector3d sum = Eigen::Vector3d::Zero();
	Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
	int inliers = 0;
	for (int i = 0; i < count; ++i) {
		const Eigen::Vector3d &p = points_[static_cast<std::size_t>(i)];
		if (std::abs(p.z() - median) > keep)
			continue;
		const Eigen::Vector3d &q = p;
		sum += q;
		outer += q * q.transpose();
		++inliers;
	}
	/* Most readings must agree: a word half on a wall, half on what is behind it has no one depth. */
	if (inliers < config_.min_inlier_fraction * count)
		return WordPointOutcome::kDepthEdge;
	const Eigen::Vector2d n = rgb_.undistortPixel(centre);
	const Eigen::Vector3d ray(n.x(), n.y(), 1.0);
	double z = median;
	Eigen::Vector3d normal = Eigen::Vector3d::Zero();
	if (inliers >= std::max(config_.min_samples, 3)) {
		const Eigen::Vector3d mean = sum / inliers;
		const Eigen::Matrix3d scatter = outer / inliers - mean * mean.transpose();
		const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
		/* A plane only where the readings span two directions (not a strip or a blob). */
		if (eigen.eigenvalues()[1] > 4.0 * std::max(eigen.eigenvalues()[0], 1e-12)) {
			normal = eigen.eigenvectors().col(0);
			if (normal.dot(mean) > 0.0)
				normal = -normal;
			const double along = normal.dot(ray);
			if (along < -0.15) /* at most about 80 degrees of incidence */
				z = normal.dot(mean) / along;
			else
				normal.setZero();
		}
	}
	if (!(z > 0.0) || !std::isfinite(z))
		return WordPointOutcome::kBadQuad;

	out.point_camera = z * ray;
	out.normal_camera = normal;
	out.samples = count;
	/*
	 * The centre's pixel noise: at least pixel_sigma, and a share of the word's size,
	 * since a word window frames its word only to within a fraction of it (windows lie
	 * on a grid of a third of their height, their widths in steps).
	 */
	const double width = 0.5 * ((corners[1] - corners[0]).norm() + (corners[2] - corners[3]).norm());
	const double height = 0.5 * ((corners[3] - corners[0]).norm() + (corners[2] - corners[1]).norm());
	const double sigma_u = std::max(config_.pixel_sigma, config_.centre_sigma_fraction * width) / rgb_.fx;
	const double sigma_v = std::max(config_.pixel_sigma, config_.centre_sigma_fraction * height) / rgb_.fy;
	const double sigma_depth = config_.depth_sigma + config_.depth_sigma_per_m2 * z * z + spread;
	if (normal.isZero()) {
		/* No surface: pixel noise across the ray, depth noise along the optical axis. */
		Eigen::Matrix3d J;
		J << z, 0.0, n.x(), 0.0, z, n.y(), 0.0, 0.0, 1.0;
		const Eigen::Vector3d variances(sigma_u * sigma_u, sigma_v * sigma_v, sigma_depth * sigma_depth);
		out.covariance = J * variances.asDiagonal() * J.transpose();
		return WordPointOutcome::kOk;
	}
	/*
	 * Through the ray-plane cut p = d r / (n.r): a centre-pixel error slides the point
	 * along the surface, by 1 / cos(incidence) more than across the ray; the plane's
	 * offset error moves it along the ray by the range noise.
	 */
	const double along = normal.dot(ray);
	const Eigen::Vector3d du = sigma_u * z * (Eigen::Vector3d::UnitX() - ray * (normal.x() / along));
	const Eigen::Vector3d dv = sigma_v * z * (Eigen::Vector3d::UnitY() - ray * (normal.y() / along));
	const Eigen::Vector3d alongRay = ray.normalized() * sigma_depth;
	out.covariance = du * du.transpose() + dv * dv.transpose() + alongRay * alongRay.transpose();
	return WordPointOutcome::kOk;
}

} /* namespace wayword::geometry */
