#include "wayword/hal/sim/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace wayword::hal::sim {

RenderTarget RenderTarget::allocate(const PinholeCamera &camera, bool with_colour)
{
	RenderTarget target;
	if (with_colour)
		target.colour.create(camera.height, camera.width, CV_8UC3);
	target.inverse_depth.create(camera.height, camera.width, CV_32FC1);
	target.surface_id.create(camera.height, camera.width, CV_16UC1);
	return target;
}

namespace {

constexpr double kNear = 0.05; /* m: closer geometry is clipped away */
constexpr int kSpan = 8;       /* pixels per mip-level decision */

struct Vertex {
	double x, y, z; /* camera frame */
};

/* Clips a convex polygon against z >= kNear (Sutherland-Hodgman, one plane). */
int clipNear(const std::array<Vertex, 4> &in, std::array<Vertex, 8> &out)
{
	int n = 0;
	for (int i = 0; i < 4; ++i) {
		const Vertex &a = in[static_cast<std::size_t>(i)];
		const Vertex &b = in[static_cast<std::size_t>((i + 1) % 4)];
		const bool aIn = a.z >= kNear, bIn = b.z >= kNear;
		if (aIn)
			out[static_cast<std::size_t>(n++)] = a;
		if (aIn != bIn) {
			const double t = (kNear - a.z) / (b.z - a.z);
			out[static_cast<std::size_t>(n++)] = {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), kNear};
		}
	}
	return n;
}

/* Bilinear look-up with wrap (power-of-two axes) or clamp. */
inline void sample(const cv::Mat &level, bool wrapU, bool wrapV, float u, float v, std::uint8_t *out)
{
	const int w = level.cols, h = level.rows;
	u -= 0.5f;
	v -= 0.5f;
	const float fu = std::floor(u), fv = std::floor(v);
	int u0 = static_cast<int>(fu), v0 = static_cast<int>(fv);
	const float au = u - fu, av = v - fv;
	int u1, v1;
	if (wrapU) {
		u0 &= w - 1;
		u1 = (u0 + 1) & (w - 1);
	} else {
		u0 = std::clamp(u0, 0, w - 1);
		u1 = std::min(u0 + 1, w - 1);
	}
	if (wrapV) {
		v0 &= h - 1;
		v1 = (v0 + 1) & (h - 1);
	} else {
		v0 = std::clamp(v0, 0, h - 1);
		v1 = std::min(v0 + 1, h - 1);
	}
	const std::uint8_t *r0 = level.ptr<std::uint8_t>(v0);
	const std::uint8_t *r1 = level.ptr<std::uint8_t>(v1);
	const float w00 = (1 - au) * (1 - av), w01 = au * (1 - av), w10 = (1 - au) * av, w11 = au * av;
	for (int c = 0; c < 3; ++c) {
		const float value = w00 * r0[u0 * 3 + c] + w01 * r0[u1 * 3 + c] + w10 * r1[u0 * 3 + c] + w11 * r1[u1 * 3 + c];
		out[c] = static_cast<std::uint8_t>(value + 0.5f);
	}
}

struct Job {
	const Surface *surface;
	double distance;
};

} /* namespace */

void Renderer::render(const Eigen::Isometry3d &T_world_camera, const PinholeCamera &camera, RenderTarget &target) const
{
	const bool colour = !target.colour.empty();
	target.inverse_depth.setTo(0.0f);
	target.surface_id.setTo(0);
	if (colour)
		target.colour.setTo(cv::Scalar(0, 0, 0));

	const Eigen::Matrix3d R_cw = T_world_camera.rotation().transpose();
	const Eigen::Vector3d cameraCentre = T_world_camera.translation();
	Eigen::Matrix3d K;
	K << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1;

	/* Front faces only, nearest first. */
	std::array<Job, 512> jobs;
	std::size_t jobCount = 0;
	for (const Surface &s : world_.surfaces()) {
		const Eigen::Vector3d n = s.normal();
		if (n.dot(cameraCentre - s.origin) <= 0.0)
			continue;
		const Eigen::Vector3d rel = cameraCentre - s.origin;
		const double a = std::clamp(rel.dot(s.right), 0.0, s.width);
		const double b = std::clamp(rel.dot(s.down), 0.0, s.height);
		const double distance = (s.origin + a * s.right + b * s.down - cameraCentre).norm();
		if (jobCount < jobs.size())
			jobs[jobCount++] = {&s, distance};
	}
	std::sort(jobs.begin(), jobs.begin() + static_cast<long>(jobCount),
		  [](const Job &x, const Job &y) { return x.distance < y.distance; });

	for (std::size_t j = 0; j < jobCount; ++j) {
		const Surface &s = *jobs[j].surface;
		const Eigen::Vector3d O = R_cw * (s.origin - cameraCentre);
		const Eigen::Vector3d U = R_cw * s.right;
		const Eigen::Vector3d V = R_cw * s.down;
		const std::array<Eigen::Vector3d, 4> corners = {O, O + U * s.width, O + U * s.width + V * s.height, O + V * s.height};
		std::array<Vertex, 4> quad;
		for (std::size_t i = 0; i < 4; ++i)
			quad[i] = {corners[i].x(), corners[i].y(), corners[i].z()};
		std::array<Vertex, 8> clipped;
		const int n = clipNear(quad, clipped);
		if (n < 3)
			continue;
		std::array<double, 8> px, py;
		double yMin = 1e30, yMax = -1e30;
		for (int i = 0; i < n; ++i) {
			const Vertex &v = clipped[static_cast<std::size_t>(i)];
			px[static_cast<std::size_t>(i)] = camera.fx * v.x / v.z + camera.cx;
			py[static_cast<std::size_t>(i)] = camera.fy * v.y / v.z + camera.cy;
			yMin = std::min(yMin, py[static_cast<std::size_t>(i)]);
			yMax = std::max(yMax, py[static_cast<std::size_t>(i)]);
		}
		/* OpenCV's pixel convention: pixel (x, y) is sampled at the point (x, y). */
		const int rowFirst = std::max(0, static_cast<int>(std::ceil(yMin)));
		const int rowLast = std::min(camera.height - 1, static_cast<int>(std::floor(yMax)));
		if (rowFirst > rowLast)
			continue;

		/* pixel (x, y, 1) -> (a, b, 1) / z, with a, b in metres on the surface. */
		Eigen::Matrix3d M;
		M.col(0) = U;
		M.col(1) = V;
		M.col(2) = O;
		const Eigen::Matrix3d H = (K * M).inverse();
		const Texture &texture = world_.textures()[static_cast<std::size_t>(s.texture)];
		const double tpm = texture.texels_per_metre;
		const float maxA = static_cast<float>(s.width), maxB = static_cast<float>(s.height);

		for (int y = rowFirst; y <= rowLast; ++y) {
			const double yc = y;
			double xl = 1e30, xr = -1e30;
			for (int i = 0; i < n; ++i) {
				const std::size_t i0 = static_cast<std::size_t>(i), i1 = static_cast<std::size_t>((i + 1) % n);
				const double y0 = py[i0], y1 = py[i1];
				if ((yc < y0) == (yc < y1))
					continue;
				const double x = px[i0] + (yc - y0) / (y1 - y0) * (px[i1] - px[i0]);
				xl = std::min(xl, x);
				xr = std::max(xr, x);
			}
			const int xFirst = std::max(0, static_cast<int>(std::ceil(xl)));
			const int xLast = std::min(camera.width - 1, static_cast<int>(std::floor(xr)));
			if (xFirst > xLast)
				continue;

			float *invZ = target.inverse_depth.ptr<float>(y);
			std::uint16_t *ids = target.surface_id.ptr<std::uint16_t>(y);
			std::uint8_t *rgb = colour ? target.colour.ptr<std::uint8_t>(y) : nullptr;
			const double x0c = xFirst;
			double A = H(0, 0) * x0c + H(0, 1) * yc + H(0, 2);
			double B = H(1, 0) * x0c + H(1, 1) * yc + H(1, 2);
			double Wz = H(2, 0) * x0c + H(2, 1) * yc + H(2, 2);
			const double dA = H(0, 0), dB = H(1, 0), dW = H(2, 0);

			int level = 0;
			float scale = static_cast<float>(tpm);
			float offU = static_cast<float>(s.texel_origin.x()), offV = static_cast<float>(s.texel_origin.y());
			for (int x = xFirst; x <= xLast; ++x, A += dA, B += dB, Wz += dW) {
				const float w = static_cast<float>(Wz);
				if (w <= invZ[x])
					continue;
				invZ[x] = w;
				ids[x] = s.id;
				if (!rgb)
					continue;
				const double inv = 1.0 / Wz;
				const float a = std::clamp(static_cast<float>(A * inv), 0.0f, maxA);
				const float b = std::clamp(static_cast<float>(B * inv), 0.0f, maxB);
				if (((x - xFirst) % kSpan) == 0) {
					/* Footprint: metres per pixel along x and y, in texels. */
					const double ax = (A + dA) / (Wz + dW) - A * inv, bx = (B + dB) / (Wz + dW) - B * inv;
					const double ay = (A + H(0, 1)) / (Wz + H(2, 1)) - A * inv, by = (B + H(1, 1)) / (Wz + H(2, 1)) - B * inv;
					const double footprint = tpm * std::sqrt(std::max(ax * ax + bx * bx, ay * ay + by * by));
					level = footprint > 1.0 ? static_cast<int>(std::log2(footprint)) : 0;
					level = std::min(level, static_cast<int>(texture.levels.size()) - 1);
					const float shrink = 1.0f / static_cast<float>(1 << level);
					scale = static_cast<float>(tpm) * shrink;
					offU = static_cast<float>(s.texel_origin.x()) * shrink;
					offV = static_cast<float>(s.texel_origin.y()) * shrink;
				}
				sample(texture.levels[static_cast<std::size_t>(level)], texture.repeat_u, texture.repeat_v,
				       a * scale + offU, b * scale + offV, rgb + 3 * x);
			}
		}
	}
}

} /* namespace wayword::hal::sim */
