#include "wayword/hal/sim/trajectory.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace wayword::hal::sim {

namespace {


double smoothstep(double x)
{
	x = std::clamp(x, 0.0, 1.0);
	return x * x * (3.0 - 2.0 * x);
}

/*
 * The walking path (all laps) as a uniform cubic B-spline over control points, with
 * an arc-length table. Positions and tangents come from the spline itself, so they
 * are smooth; the table only maps distance to the spline parameter.
 */
struct Path {
	std::vector<Eigen::Vector2d> control;
	std::vector<double> parameter; /* spline parameter at each table entry */
	std::vector<double> length;    /* arc length at each table entry */

	/* Position and unit tangent at spline parameter u in [1, control.size() - 2). */
	Eigen::Vector2d evaluate(double u, Eigen::Vector2d &tangent) const
	{
		std::size_t i = static_cast<std::size_t>(u);
		i = std::clamp<std::size_t>(i, 1, control.size() - 3);
		const double t = u - static_cast<double>(i);
		const double b0 = (1 - t) * (1 - t) * (1 - t) / 6, b1 = (3 * t * t * t - 6 * t * t + 4) / 6;
		const double b2 = (-3 * t * t * t + 3 * t * t + 3 * t + 1) / 6, b3 = t * t * t / 6;
		const double d0 = -(1 - t) * (1 - t) / 2, d1 = (3 * t * t - 4 * t) / 2;
		const double d2 = (-3 * t * t + 2 * t + 1) / 2, d3 = t * t / 2;
		const Eigen::Vector2d &c0 = control[i - 1], &c1 = control[i], &c2 = control[i + 1], &c3 = control[i + 2];
		tangent = (d0 * c0 + d1 * c1 + d2 * c2 + d3 * c3).normalized();
		return b0 * c0 + b1 * c1 + b2 * c2 + b3 * c3;
	}

	Eigen::Vector2d at(double s, Eigen::Vector2d &tangent) const
	{
		s = std::clamp(s, 0.0, length.back());
		const auto it = std::upper_bound(length.begin(), length.end(), s);
		std::size_t k = static_cast<std::size_t>(std::max<long>(1, it - length.begin())) - 1;
		k = std::min(k, length.size() - 2);
		const double span = length[k + 1] - length[k];
		const double f = span > 0 ? (s - length[k]) / span : 0.0;
		return evaluate(parameter[k] + f * (parameter[k + 1] - parameter[k]), tangent);
	}

	double total() const { return length.back(); }
};

/*
 * The corridor centreline (counter-clockwise, starting mid-way along the south
 * corridor heading east) with a smooth lateral wander that differs per lap; corners
 * are rounded by a closed cubic B-spline through the control points.
 */
Path buildPath(const Scene &scene, std::mt19937_64 &random)
{
	const Layout &l = scene.layout;
	const double c = l.corridor_width / 2;
	const Eigen::Vector2d corners[4] = {{l.width - c, c}, {l.width - c, l.depth - c}, {c, l.depth - c}, {c, c}};
	/* Start near the south-west corner heading east: the lexicon is read in order. */
	const Eigen::Vector2d start(c + 0.2, c);
	std::vector<Eigen::Vector2d> centre;
	centre.push_back(start);
	Eigen::Vector2d from = start;
	for (int k = 0; k < 5; ++k) {
		const Eigen::Vector2d to = k < 4 ? corners[k] : start;
		const double len = (to - from).norm();
		const int steps = std::max(1, static_cast<int>(len / 0.8));
		for (int i = 1; i <= steps; ++i)
			centre.push_back(from + (to - from) * (static_cast<double>(i) / steps));
		from = to;
	}
	centre.pop_back(); /* closed: the start is the first point */

	std::uniform_real_distribution<double> phase(0.0, 2 * std::numbers::pi);
	std::vector<Eigen::Vector2d> control;
	const int laps = scene.motion.laps;
	const double wander = scene.motion.lateral_wander;
	for (int lap = 0; lap < laps + 1; ++lap) {
		const double p1 = phase(random), p2 = phase(random);
		for (std::size_t i = 0; i < centre.size(); ++i) {
			const Eigen::Vector2d prev = centre[(i + centre.size() - 1) % centre.size()];
			const Eigen::Vector2d next = centre[(i + 1) % centre.size()];
			const Eigen::Vector2d dir = (next - prev).normalized();
			const Eigen::Vector2d left(-dir.y(), dir.x());
			const double t = static_cast<double>(i) / static_cast<double>(centre.size());
			const double offset = wander * (0.6 * std::sin(2 * std::numbers::pi * 3 * t + p1) + 0.4 * std::sin(2 * std::numbers::pi * 7 * t + p2));
			control.push_back(centre[i] + left * offset);
		}
	}

	Path path;
	path.control = std::move(control);
	constexpr int kSteps = 64; /* table entries per spline segment */
	const double first = 1.0, last = static_cast<double>(path.control.size()) - 2.0 - 1e-9;
	Eigen::Vector2d tangent, previous = path.evaluate(first, tangent);
	double length = 0.0;
	for (double u = first; u <= last; u += 1.0 / kSteps) {
		const Eigen::Vector2d p = path.evaluate(u, tangent);
		length += (p - previous).norm();
		previous = p;
		path.parameter.push_back(u);
		path.length.push_back(length);
	}
	return path;
}

/* Zero-phase exponential smoothing (forward then backward pass). */
void smooth(std::vector<double> &values, double tau, double dt)
{
	const double alpha = dt / (tau + dt);
	for (std::size_t i = 1; i < values.size(); ++i)
		values[i] = values[i - 1] + alpha * (values[i] - values[i - 1]);
	for (std::size_t i = values.size() - 1; i-- > 0;)
		values[i] = values[i + 1] + alpha * (values[i] - values[i + 1]);
}

} /* namespace */

Eigen::Matrix3d bodyToCameraRotation()
{
	/* Columns: the optical x (right), y (down), z (forward) axes in body coordinates. */
	Eigen::Matrix3d R_body_camera;
	R_body_camera << 0, 0, 1, -1, 0, 0, 0, -1, 0;
	return R_body_camera;
}

Expected<WalkTrajectory> WalkTrajectory::build(const World &world, std::uint64_t seed, double max_duration)
{
	const Scene &scene = world.scene();
	const MotionSpec &motion = scene.motion;
	std::mt19937_64 random(seed * 6364136223846793005ull + 1442695040888963407ull);
	std::uniform_real_distribution<double> unit(0.0, 1.0);
	const Path path = buildPath(scene, random);
	WalkTrajectory trajectory;
	const double oneLap = 2 * (scene.layout.width - scene.layout.corridor_width) +
			      2 * (scene.layout.depth - scene.layout.corridor_width);
	trajectory.loopLength_ = oneLap;
	const double totalLength = std::min(path.total() - 1.0, oneLap * motion.laps);

	/* Where along the path each sign is passed, for pauses. */
	std::vector<double> signStops;
	for (const WordBox &box : world.words()) {
		double best = 1e30, bestS = 0;
		for (double along = 0.0; along < oneLap; along += 0.05) {
			Eigen::Vector2d tangent;
			const double d = (path.at(along, tangent) - box.centre.head<2>()).norm();
			if (d < best) {
				best = d;
				bestS = along;
			}
		}
		for (int lap = 0; lap < motion.laps; ++lap)
			signStops.push_back(bestS + lap * oneLap - 0.8);
	}
	std::sort(signStops.begin(), signStops.end());

	/* Speed: smoothstep segments between random targets, with pauses before signs. */
	const double dt = kKnotSpacing;
	std::vector<double> speed, along;
	double s = 0.0, t = 0.0;
	double segStart = 0.0, segEnd = 2.0, v0 = 0.0, v1 = motion.min_speed + unit(random) * (motion.max_speed - motion.min_speed);
	double holdUntil = -1.0;
	std::size_t nextStop = 0;
	bool pausing = false;
	while (s < totalLength && (max_duration <= 0.0 || t <= max_duration + 0.5)) {
		if (t >= segEnd) {
			v0 = v1;
			segStart = t;
			while (nextStop < signStops.size() && signStops[nextStop] < s + 0.5)
				++nextStop;
			if (pausing) {
				pausing = false;
				holdUntil = t + 1.0 + 1.5 * unit(random);
				v1 = 0.0;
				segEnd = holdUntil;
			} else if (nextStop < signStops.size() && signStops[nextStop] - s < 1.5 && v0 > 0.0 &&
				   unit(random) < motion.pause_probability) {
				++nextStop;
				pausing = true;
				v1 = 0.0;
				segEnd = t + 1.2;
			} else {
				v1 = motion.min_speed + unit(random) * (motion.max_speed - motion.min_speed);
				segEnd = t + 2.0 + 2.0 * unit(random);
			}
		}
		const double v = v0 + (v1 - v0) * smoothstep((t - segStart) / (segEnd - segStart));
		speed.push_back(v);
		along.push_back(s);
		s += v * dt;
		t += dt;
	}
	if (speed.size() < 16)
		return makeError(StatusCode::kInvalidArgument, "sim: the walk is too short (", t, " s)");

	/* Heading from the path, aim towards signs, sweeps, bobbing. */
	const std::size_t n = along.size();
	std::vector<double> x(n), y(n), z(n), heading(n), aimYaw(n), aimPitch(n);
	const double sweep = motion.head_sweep_deg * std::numbers::pi / 180.0;
	const double sweepPhase = 2 * std::numbers::pi * unit(random);
	double previousHeading = 0.0;
	for (std::size_t i = 0; i < n; ++i) {
		Eigen::Vector2d tangent;
		const Eigen::Vector2d p = path.at(along[i], tangent);
		x[i] = p.x();
		y[i] = p.y();
		z[i] = motion.camera_height + 0.015 * std::sin(2 * std::numbers::pi * along[i] / 0.7);
		double h = std::atan2(tangent.y(), tangent.x());
		if (i > 0) {
			while (h - previousHeading > std::numbers::pi)
				h -= 2 * std::numbers::pi;
			while (h - previousHeading < -std::numbers::pi)
				h += 2 * std::numbers::pi;
		}
		heading[i] = previousHeading = h;

		double bestWeight = 0.0, yawOffset = 0.0, pitch = 0.0;
		for (const WordBox &box : world.words()) {
			const Eigen::Vector2d to = box.centre.head<2>() - p;
			const double d = to.norm();
			if (d > motion.aim_distance || d < 0.3)
				continue;
			/* Only signs whose face is towards the walker. */
			if (box.normal.head<2>().dot(-to) <= 0.0)
				continue;
			double angle = std::atan2(to.y(), to.x()) - h;
			angle = std::remainder(angle, 2 * std::numbers::pi);
			if (std::abs(angle) > 1.75)
				continue;
			const double weight = (1.0 - d / motion.aim_distance) * (1.0 - std::abs(angle) / 2.0);
			if (weight > bestWeight) {
				bestWeight = weight;
				yawOffset = angle * std::min(1.0, 1.6 * weight + 0.2);
				pitch = std::atan2(box.centre.z() - z[i], d) * 0.8;
			}
		}
		aimYaw[i] = yawOffset;
		aimPitch[i] = pitch;
	}
	smooth(aimYaw, 0.5, dt);
	smooth(aimPitch, 0.5, dt);

	trajectory.knots_.resize(n);
	for (std::size_t i = 0; i < n; ++i) {
		const double ti = static_cast<double>(i) * dt;
		Knot &k = trajectory.knots_[i];
		k.x = x[i];
		k.y = y[i];
		k.z = z[i];
		k.yaw = heading[i] + aimYaw[i] + sweep * std::sin(2 * std::numbers::pi * ti / 7.0 + sweepPhase);
		k.pitch = aimPitch[i] + 0.04 * std::sin(2 * std::numbers::pi * ti / 5.3 + 1.0);
		k.roll = 0.03 * std::sin(2 * std::numbers::pi * ti / 8.9 + 2.0);
		k.s = along[i];
	}
	/* The spline needs a knot on either side of every evaluated span. */
	trajectory.duration_ = static_cast<double>(n - 3) * dt;
	if (max_duration > 0.0)
		trajectory.duration_ = std::min(trajectory.duration_, max_duration);
	return trajectory;
}

WalkTrajectory::Knot WalkTrajectory::evaluate(double t) const
{
	const double position = std::clamp(t, 0.0, duration_) / kKnotSpacing;
	std::size_t i = static_cast<std::size_t>(position);
	i = std::min(i, knots_.size() - 3);
	const double u = position - static_cast<double>(i);
	const double b0 = (1 - u) * (1 - u) * (1 - u) / 6, b1 = (3 * u * u * u - 6 * u * u + 4) / 6;
	const double b2 = (-3 * u * u * u + 3 * u * u + 3 * u + 1) / 6, b3 = u * u * u / 6;
	const Knot &k0 = knots_[i == 0 ? 0 : i - 1], &k1 = knots_[i], &k2 = knots_[i + 1], &k3 = knots_[i + 2];
	auto mix = [&](double Knot::*field) { return b0 * k0.*field + b1 * k1.*field + b2 * k2.*field + b3 * k3.*field; };
	return {mix(&Knot::x), mix(&Knot::y), mix(&Knot::z), mix(&Knot::yaw), mix(&Knot::pitch), mix(&Knot::roll), mix(&Knot::s)};
}

Eigen::Isometry3d WalkTrajectory::cameraPose(double t) const
{
	const Knot k = evaluate(t);
	/* Pitch up is a negative rotation about the body's left (y) axis. */
	const Eigen::Matrix3d R_world_body = (Eigen::AngleAxisd(k.yaw, Eigen::Vector3d::UnitZ()) *
					      Eigen::AngleAxisd(-k.pitch, Eigen::Vector3d::UnitY()) *
					      Eigen::AngleAxisd(k.roll, Eigen::Vector3d::UnitX()))
						     .toRotationMatrix();
	Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
	T.linear() = R_world_body * bodyToCameraRotation();
	T.translation() = Eigen::Vector3d(k.x, k.y, k.z);
	return T;
}

double WalkTrajectory::distance(double t) const
{
	return evaluate(t).s;
}

} /* namespace wayword::hal::sim */
