#include "wayword/hal/sim/scene.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <set>

#include <opencv2/core.hpp>

namespace wayword::hal::sim {

namespace {

constexpr const char *kWallNames[kWallCount] = {"outer_south", "outer_east", "outer_north", "outer_west",
						 "inner_south", "inner_east", "inner_north", "inner_west"};
constexpr const char *kFinishNames[] = {"painted", "brick", "tiles"};
constexpr const char *kStyleNames[] = {"dark_on_light", "light_on_dark"};
constexpr const char *kKindNames[] = {"lexicon", "door", "distractor"};
constexpr const char *kClutterNames[] = {"bulletin_board", "extinguisher_box", "brick_panel", "fence_panel"};

/* The fonts of Debian's fonts-liberation2 and fonts-dejavu-core. */
const std::vector<std::string> &knownFonts()
{
	static const std::vector<std::string> fonts = {
		"LiberationSans-Regular", "LiberationSans-Bold", "LiberationSerif-Regular",
		"LiberationSerif-Bold", "LiberationMono-Regular", "LiberationMono-Bold",
		"DejaVuSans", "DejaVuSans-Bold", "DejaVuSerif", "DejaVuSerif-Bold", "DejaVuSansMono"};
	return fonts;
}

double wallLength(const Layout &layout, WallId wall)
{
	const double c = layout.corridor_width;
	switch (wall) {
	case WallId::kOuterSouth: case WallId::kOuterNorth: return layout.width;
	case WallId::kOuterEast: case WallId::kOuterWest: return layout.depth;
	case WallId::kInnerSouth: case WallId::kInnerNorth: return layout.width - 2 * c;
	case WallId::kInnerEast: case WallId::kInnerWest: return layout.depth - 2 * c;
	}
	return 0.0;
}

} /* namespace */

const char *wallName(WallId wall) { return kWallNames[static_cast<int>(wall)]; }
const char *wallFinishName(WallFinish finish) { return kFinishNames[static_cast<int>(finish)]; }

const std::vector<std::string> &gettysburgLexicon()
{
	static const std::vector<std::string> words = {
		"FOUR", "SCORE", "AND", "SEVEN", "YEARS", "AGO", "OUR", "FATHERS", "BROUGHT",
		"FORTH", "THIS", "CONTINENT", "NEW", "NATION", "CONCEIVED", "LIBERTY", "DEDICATED",
		"THE", "PROPOSITION", "THAT", "ALL", "MEN", "ARE", "CREATED", "EQUAL"};
	return words;
}

std::vector<std::string> sceneLexicon(const Scene &scene)
{
	std::vector<std::string> words;
	for (const SignSpec &sign : scene.signs)
		if (sign.kind == SignKind::kLexicon &&
		    std::find(words.begin(), words.end(), sign.text) == words.end())
			words.push_back(sign.text);
	return words;
}

Scene defaultScene(std::uint64_t seed)
{
	Scene scene;
	std::mt19937_64 random(seed * 0x9E3779B97F4A7C15ull + 12345);
	auto uniform = [&random](double lo, double hi) {
		return std::uniform_real_distribution<double>(lo, hi)(random);
	};
	const Layout &layout = scene.layout;
	const double c = layout.corridor_width;

	scene.walls.fill(WallFinish::kPainted);
	scene.walls[static_cast<int>(WallId::kInnerNorth)] = WallFinish::kBrick;
	scene.walls[static_cast<int>(WallId::kOuterEast)] = WallFinish::kTiles;

	/*
	 * Lexicon signs on the outer walls in walking order (counter-clockwise: south
	 * corridor eastwards first), 1 to 2 m apart, kept clear of the corners.
	 */
	const std::vector<std::string> &fonts = knownFonts();
	const WallId outer[] = {WallId::kOuterSouth, WallId::kOuterEast, WallId::kOuterNorth, WallId::kOuterWest};
	std::size_t word = 0;
	for (WallId wall : outer) {
		const double length = wallLength(layout, wall);
		/* Walking direction runs from the wall's right end to its left (offset decreasing). */
		double offset = length - c - 0.6;
		while (word < gettysburgLexicon().size() && offset > c + 0.6) {
			SignSpec sign;
			sign.text = gettysburgLexicon()[word++];
			sign.wall = wall;
			sign.offset = offset;
			sign.height = uniform(1.3, 1.8);
			sign.letter_height = uniform(0.07, 0.16);
			sign.font = fonts[static_cast<std::size_t>(random() % fonts.size())];
			sign.style = uniform(0, 1) < 0.3 ? SignStyle::kLightOnDark : SignStyle::kDarkOnLight;
			sign.kind = SignKind::kLexicon;
			scene.signs.push_back(sign);
			const double plateWidth = sign.letter_height * 0.75 * static_cast<double>(sign.text.size()) + 0.1;
			offset -= std::max(uniform(1.0, 2.0), plateWidth + 0.3);
		}
	}

	/* Doors with room signs on the inner walls, distractor text and clutter between. */
	const WallId inner[] = {WallId::kInnerSouth, WallId::kInnerEast, WallId::kInnerNorth, WallId::kInnerWest};
	const char *rooms[] = {"ROOM 213", "LAB 32-D", "ROOM 215", "OFFICE 110", "ROOM 217", "LAB 34-G", "ROOM 219", "STORAGE"};
	const char *distractors[] = {"EXIT", "PUSH", "NO SMOKING", "FIRE DOOR", "KEEP CLEAR", "STAIRS", "WET FLOOR", "PRIVATE"};
	int door = 0, distractor = 0;
	for (WallId wall : inner) {
		const double length = wallLength(layout, wall);
		for (double offset = 1.6; offset + 1.6 < length; offset += uniform(4.5, 6.0)) {
			DoorSpec d;
			d.wall = wall;
			d.offset = offset;
			scene.doors.push_back(d);
			SignSpec roomSign;
			roomSign.text = rooms[door % 8];
			roomSign.wall = wall;
			roomSign.offset = offset + 0.85;
			roomSign.height = 1.55;
			roomSign.letter_height = 0.05;
			roomSign.font = door % 2 ? "DejaVuSans-Bold" : "LiberationSans-Regular";
			roomSign.style = door % 3 == 0 ? SignStyle::kLightOnDark : SignStyle::kDarkOnLight;
			roomSign.kind = SignKind::kDoor;
			scene.signs.push_back(roomSign);
			++door;

			const double gap = offset + 2.2;
			if (gap + 1.4 < length) {
				if (distractor % 2 == 0) {
					ClutterSpec board;
					board.kind = distractor % 4 == 0 ? ClutterKind::kBulletinBoard : ClutterKind::kFencePanel;
					board.wall = wall;
					board.offset = gap + 0.7;
					board.height = 1.45;
					board.width = 1.1;
					board.tall = 0.8;
					scene.clutter.push_back(board);
				} else {
					SignSpec text;
					text.text = distractors[distractor % 8];
					text.wall = wall;
					text.offset = gap + 0.6;
					text.height = uniform(1.6, 1.9);
					text.letter_height = uniform(0.06, 0.1);
					text.font = fonts[static_cast<std::size_t>(random() % fonts.size())];
					text.style = SignStyle::kLightOnDark;
					text.kind = SignKind::kDistractor;
					scene.signs.push_back(text);
					ClutterSpec box;
					box.kind = ClutterKind::kExtinguisherBox;
					box.wall = wall;
					box.offset = gap + 1.3;
					box.height = 0.9;
					box.width = 0.35;
					box.tall = 0.6;
					scene.clutter.push_back(box);
				}
				++distractor;
			}
		}
	}
	ClutterSpec brick;
	brick.kind = ClutterKind::kBrickPanel;
	brick.wall = WallId::kOuterWest;
	brick.offset = layout.depth / 2;
	brick.height = 0.6;
	brick.width = 2.0;
	brick.tall = 1.0;
	scene.clutter.push_back(brick);
	return scene;
}

/* ---------------------------------------------------------------- validation */

namespace {

Status rangeError(const std::string &key, double value, double lo, double hi)
{
	return makeError(StatusCode::kOutOfRange, "scene: '", key, "' is ", value, ", outside ", lo, "..", hi);
}

Status checkRange(const std::string &key, double value, double lo, double hi)
{
	if (!std::isfinite(value) || value < lo || value > hi)
		return rangeError(key, value, lo, hi);
	return Status::ok();
}

} /* namespace */

Status validateScene(const Scene &scene)
{
	const Layout &l = scene.layout;
	WAYWORD_RETURN_IF_ERROR(checkRange("layout.width", l.width, 5.0, 200.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("layout.depth", l.depth, 5.0, 200.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("layout.corridor_width", l.corridor_width, 1.2, 10.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("layout.height", l.height, 2.0, 6.0));
	if (2 * l.corridor_width + 1.0 > std::min(l.width, l.depth))
		return makeError(StatusCode::kInvalidArgument, "scene: 'layout.corridor_width' ", l.corridor_width,
				 " makes the walls overlap: the inner block needs width and depth above ",
				 "2 x corridor_width + 1 m");

	for (std::size_t i = 0; i < scene.signs.size(); ++i) {
		const SignSpec &s = scene.signs[i];
		const std::string key = "signs[" + std::to_string(i) + "]";
		if (s.text.empty() || s.text.size() > 40)
			return makeError(StatusCode::kInvalidArgument, "scene: '", key, ".text' must have 1 to 40 characters");
		for (char ch : s.text)
			if (ch < 0x20 || ch > 0x7e)
				return makeError(StatusCode::kInvalidArgument, "scene: '", key, ".text' '", s.text,
						 "' has a character outside printable ASCII");
		WAYWORD_RETURN_IF_ERROR(checkRange(key + ".letter_height", s.letter_height, 0.03, 0.5));
		const double plateWidth = s.letter_height * 0.8 * static_cast<double>(s.text.size()) + 2 * 0.5 * s.letter_height;
		const double plateHeight = s.letter_height * 1.8;
		const double length = wallLength(l, s.wall);
		if (s.offset - plateWidth / 2 < 0.0 || s.offset + plateWidth / 2 > length)
			return makeError(StatusCode::kOutOfRange, "scene: '", key, ".offset' ", s.offset,
					 " puts the sign '", s.text, "' (about ", plateWidth, " m wide) off its wall ",
					 wallName(s.wall), " (0..", length, " m)");
		if (s.height - plateHeight / 2 < 0.0 || s.height + plateHeight / 2 > l.height)
			return makeError(StatusCode::kOutOfRange, "scene: '", key, ".height' ", s.height,
					 " puts the sign '", s.text, "' above the ceiling or below the floor");
		if (std::find(knownFonts().begin(), knownFonts().end(), s.font) == knownFonts().end())
			return makeError(StatusCode::kNotFound, "scene: '", key, ".font' '", s.font,
					 "' is not one of the packaged fonts (LiberationSans-Bold, DejaVuSans, ...)");
	}
	for (std::size_t i = 0; i < scene.doors.size(); ++i) {
		const DoorSpec &d = scene.doors[i];
		const std::string key = "doors[" + std::to_string(i) + "]";
		WAYWORD_RETURN_IF_ERROR(checkRange(key + ".width", d.width, 0.5, 3.0));
		WAYWORD_RETURN_IF_ERROR(checkRange(key + ".height", d.height, 1.5, l.height));
		if (d.offset - d.width / 2 < 0.0 || d.offset + d.width / 2 > wallLength(l, d.wall))
			return makeError(StatusCode::kOutOfRange, "scene: '", key, ".offset' ", d.offset,
					 " puts the door off its wall ", wallName(d.wall));
	}
	for (std::size_t i = 0; i < scene.clutter.size(); ++i) {
		const ClutterSpec &c = scene.clutter[i];
		const std::string key = "clutter[" + std::to_string(i) + "]";
		WAYWORD_RETURN_IF_ERROR(checkRange(key + ".width", c.width, 0.05, 10.0));
		WAYWORD_RETURN_IF_ERROR(checkRange(key + ".tall", c.tall, 0.05, l.height));
		if (c.offset - c.width / 2 < 0.0 || c.offset + c.width / 2 > wallLength(l, c.wall))
			return makeError(StatusCode::kOutOfRange, "scene: '", key, ".offset' ", c.offset,
					 " puts the object off its wall ", wallName(c.wall));
		if (c.height - c.tall / 2 < 0.0 || c.height + c.tall / 2 > l.height)
			return makeError(StatusCode::kOutOfRange, "scene: '", key, ".height' ", c.height,
					 " puts the object through the floor or ceiling");
	}

	const MotionSpec &m = scene.motion;
	if (m.laps < 1 || m.laps > 100)
		return rangeError("motion.laps", m.laps, 1, 100);
	WAYWORD_RETURN_IF_ERROR(checkRange("motion.min_speed", m.min_speed, 0.1, 3.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("motion.max_speed", m.max_speed, m.min_speed, 3.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("motion.camera_height", m.camera_height, 0.3, l.height - 0.2));
	WAYWORD_RETURN_IF_ERROR(checkRange("motion.pause_probability", m.pause_probability, 0.0, 1.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("motion.head_sweep_deg", m.head_sweep_deg, 0.0, 45.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("motion.aim_distance", m.aim_distance, 0.5, 20.0));
	/* The walker keeps 0.3 m from the walls: more wander would walk through one. */
	const double maxWander = l.corridor_width / 2 - 0.3;
	if (!std::isfinite(m.lateral_wander) || m.lateral_wander < 0.0 || m.lateral_wander > maxWander)
		return makeError(StatusCode::kOutOfRange, "scene: 'motion.lateral_wander' ", m.lateral_wander,
				 " m would take the camera path through a wall (at most ", maxWander,
				 " m in a ", l.corridor_width, " m corridor)");

	const SensorSpec &s = scene.sensors;
	auto checkCamera = [](const char *name, int w, int h, double fx, double fy, double rate) -> Status {
		const std::string k(name);
		if (w < 16 || w > 8192)
			return rangeError(k + ".width", w, 16, 8192);
		if (h < 16 || h > 8192)
			return rangeError(k + ".height", h, 16, 8192);
		WAYWORD_RETURN_IF_ERROR(checkRange(k + ".fx", fx, 10.0, 20000.0));
		WAYWORD_RETURN_IF_ERROR(checkRange(k + ".fy", fy, 10.0, 20000.0));
		return checkRange(k + ".rate", rate, 0.1, 120.0);
	};
	WAYWORD_RETURN_IF_ERROR(checkCamera("sensors.rgb", s.rgb.width, s.rgb.height, s.rgb.fx, s.rgb.fy, s.rgb.rate));
	WAYWORD_RETURN_IF_ERROR(checkCamera("sensors.depth", s.depth.width, s.depth.height, s.depth.fx, s.depth.fy, s.depth.rate));
	for (std::size_t i = 0; i < 5; ++i)
		WAYWORD_RETURN_IF_ERROR(checkRange("sensors.rgb.distortion[" + std::to_string(i) + "]", s.rgb.distortion[i], -0.3, 0.3));
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.rgb.exposure_ms", s.rgb.exposure_ms, 0.0, 100.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.rgb.noise", s.rgb.noise, 0.0, 50.0));
	if (s.rgb.format != "png" && s.rgb.format != "jpg")
		return makeError(StatusCode::kInvalidArgument, "scene: 'sensors.rgb.format' '", s.rgb.format, "' must be png or jpg");
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.depth.scale", s.depth.scale, 1.0, 100000.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.depth.min_range", s.depth.min_range, 0.0, 10.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.depth.max_range", s.depth.max_range, s.depth.min_range, 65535.0 / s.depth.scale));
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.depth.noise_at_1m", s.depth.noise_at_1m, 0.0, 0.2));
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.depth.grazing_limit_deg", s.depth.grazing_limit_deg, 10.0, 90.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.depth.dropout", s.depth.dropout, 0.0, 0.9));
	for (std::size_t i = 0; i < 3; ++i)
		WAYWORD_RETURN_IF_ERROR(checkRange("sensors.depth.offset_from_rgb[" + std::to_string(i) + "]", s.depth.offset_from_rgb[i], -0.2, 0.2));
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.imu.rate", s.imu.rate, 10.0, 2000.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.imu.accel_noise", s.imu.accel_noise, 0.0, 5.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.imu.gyro_noise", s.imu.gyro_noise, 0.0, 1.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.imu.accel_bias_walk", s.imu.accel_bias_walk, 0.0, 1.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.imu.gyro_bias_walk", s.imu.gyro_bias_walk, 0.0, 1.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.imu.accel_bias", s.imu.accel_bias, 0.0, 2.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.imu.gyro_bias", s.imu.gyro_bias, 0.0, 0.5));
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.vio.rate", s.vio.rate, 1.0, 1000.0));
	WAYWORD_RETURN_IF_ERROR(checkRange("sensors.vio.drift_percent", s.vio.drift_percent, 0.0, 20.0));
	return Status::ok();
}

/* ---------------------------------------------------------------- scene files */

namespace {

/* Reads one FileStorage map, refusing keys it does not know. */
class MapReader
{
public:
	MapReader(cv::FileNode node, std::string path) : node_(node), path_(std::move(path)) {}

	Status expectMap() const
	{
		if (!node_.isMap())
			return makeError(StatusCode::kParseError, "scene: '", path_, "' must be a mapping");
		return Status::ok();
	}

	Status allowOnly(std::initializer_list<const char *> allowed) const
	{
		for (const std::string &key : node_.keys()) {
			if (std::none_of(allowed.begin(), allowed.end(), [&](const char *a) { return key == a; }))
				return makeError(StatusCode::kParseError, "scene: unknown key '", join(key), "'");
		}
		return Status::ok();
	}

	std::string join(const std::string &key) const { return path_.empty() ? key : path_ + "." + key; }

	template<typename T>
	Status number(const char *key, T &out) const
	{
		cv::FileNode n = node_[key];
		if (n.empty() || n.isNone())
			return Status::ok(); /* absent: keep the default */
		if (!n.isInt() && !n.isReal())
			return makeError(StatusCode::kParseError, "scene: '", join(key), "' must be a number");
		if constexpr (std::is_integral_v<T>) {
			if (!n.isInt())
				return makeError(StatusCode::kParseError, "scene: '", join(key), "' must be an integer");
			out = static_cast<T>(static_cast<int>(n));
		} else {
			out = static_cast<T>(static_cast<double>(n));
		}
		return Status::ok();
	}

	Status text(const char *key, std::string &out) const
	{
		cv::FileNode n = node_[key];
		if (n.empty() || n.isNone())
			return Status::ok();
		if (!n.isString())
			return makeError(StatusCode::kParseError, "scene: '", join(key), "' must be a string");
		out = static_cast<std::string>(n);
		return Status::ok();
	}

	template<std::size_t N>
	Status numbers(const char *key, std::array<double, N> &out) const
	{
		cv::FileNode n = node_[key];
		if (n.empty() || n.isNone())
			return Status::ok();
		if (!n.isSeq() || n.size() != N)
			return makeError(StatusCode::kParseError, "scene: '", join(key), "' must be a list of ", N, " numbers");
		for (std::size_t i = 0; i < N; ++i) {
			cv::FileNode item = n[static_cast<int>(i)];
			if (!item.isInt() && !item.isReal())
				return makeError(StatusCode::kParseError, "scene: '", join(key), "[", i, "]' must be a number");
			out[i] = static_cast<double>(item);
		}
		return Status::ok();
	}

	template<std::size_t N, typename E>
	Status choice(const char *key, const char *const (&names)[N], E &out) const
	{
		std::string value;
		WAYWORD_RETURN_IF_ERROR(text(key, value));
		if (value.empty())
			return Status::ok();
		for (std::size_t i = 0; i < N; ++i)
			if (value == names[i]) {
				out = static_cast<E>(i);
				return Status::ok();
			}
		std::string options;
		for (const char *name : names)
			options += std::string(options.empty() ? "" : ", ") + name;
		return makeError(StatusCode::kParseError, "scene: '", join(key), "' is '", value, "'; one of: ", options);
	}

	MapReader child(const char *key) const { return MapReader(node_[key], join(key)); }
	bool has(const char *key) const { return !node_[key].empty() && !node_[key].isNone(); }
	cv::FileNode node() const { return node_; }
	const std::string &path() const { return path_; }

private:
	cv::FileNode node_;
	std::string path_;
};

template<typename Item>
Status readList(const MapReader &parent, const char *key, std::vector<Item> &out,
		const std::function<Status(const MapReader &, Item &)> &readItem)
{
	if (!parent.has(key))
		return Status::ok();
	cv::FileNode list = parent.node()[key];
	if (!list.isSeq())
		return makeError(StatusCode::kParseError, "scene: '", parent.join(key), "' must be a list");
	out.clear();
	for (std::size_t i = 0; i < list.size(); ++i) {
		MapReader item(list[static_cast<int>(i)], parent.join(key) + "[" + std::to_string(i) + "]");
		WAYWORD_RETURN_IF_ERROR(item.expectMap());
		Item value;
		WAYWORD_RETURN_IF_ERROR(readItem(item, value));
		out.push_back(value);
	}
	return Status::ok();
}

Status readScene(const MapReader &root, Scene &scene)
{
	WAYWORD_RETURN_IF_ERROR(root.allowOnly({"layout", "walls", "signs", "doors", "clutter", "motion", "sensors"}));
	if (root.has("layout")) {
		MapReader r = root.child("layout");
		WAYWORD_RETURN_IF_ERROR(r.expectMap());
		WAYWORD_RETURN_IF_ERROR(r.allowOnly({"width", "depth", "corridor_width", "height"}));
		WAYWORD_RETURN_IF_ERROR(r.number("width", scene.layout.width));
		WAYWORD_RETURN_IF_ERROR(r.number("depth", scene.layout.depth));
		WAYWORD_RETURN_IF_ERROR(r.number("corridor_width", scene.layout.corridor_width));
		WAYWORD_RETURN_IF_ERROR(r.number("height", scene.layout.height));
	}
	if (root.has("walls")) {
		MapReader r = root.child("walls");
		WAYWORD_RETURN_IF_ERROR(r.expectMap());
		WAYWORD_RETURN_IF_ERROR(r.allowOnly({"outer_south", "outer_east", "outer_north", "outer_west",
						     "inner_south", "inner_east", "inner_north", "inner_west"}));
		for (int i = 0; i < kWallCount; ++i)
			WAYWORD_RETURN_IF_ERROR(r.choice(kWallNames[i], kFinishNames, scene.walls[static_cast<std::size_t>(i)]));
	}
	WAYWORD_RETURN_IF_ERROR(readList<SignSpec>(root, "signs", scene.signs, [](const MapReader &r, SignSpec &s) -> Status {
		WAYWORD_RETURN_IF_ERROR(r.allowOnly({"text", "wall", "offset", "height", "letter_height", "font", "style", "kind"}));
		if (!r.has("text") || !r.has("wall") || !r.has("offset"))
			return makeError(StatusCode::kParseError, "scene: '", r.path(), "' needs text, wall and offset");
		WAYWORD_RETURN_IF_ERROR(r.text("text", s.text));
		WAYWORD_RETURN_IF_ERROR(r.choice("wall", kWallNames, s.wall));
		WAYWORD_RETURN_IF_ERROR(r.number("offset", s.offset));
		WAYWORD_RETURN_IF_ERROR(r.number("height", s.height));
		WAYWORD_RETURN_IF_ERROR(r.number("letter_height", s.letter_height));
		WAYWORD_RETURN_IF_ERROR(r.text("font", s.font));
		WAYWORD_RETURN_IF_ERROR(r.choice("style", kStyleNames, s.style));
		return r.choice("kind", kKindNames, s.kind);
	}));
	WAYWORD_RETURN_IF_ERROR(readList<DoorSpec>(root, "doors", scene.doors, [](const MapReader &r, DoorSpec &d) -> Status {
		WAYWORD_RETURN_IF_ERROR(r.allowOnly({"wall", "offset", "width", "height"}));
		if (!r.has("wall") || !r.has("offset"))
			return makeError(StatusCode::kParseError, "scene: '", r.path(), "' needs wall and offset");
		WAYWORD_RETURN_IF_ERROR(r.choice("wall", kWallNames, d.wall));
		WAYWORD_RETURN_IF_ERROR(r.number("offset", d.offset));
		WAYWORD_RETURN_IF_ERROR(r.number("width", d.width));
		return r.number("height", d.height);
	}));
	WAYWORD_RETURN_IF_ERROR(readList<ClutterSpec>(root, "clutter", scene.clutter, [](const MapReader &r, ClutterSpec &c) -> Status {
		WAYWORD_RETURN_IF_ERROR(r.allowOnly({"kind", "wall", "offset", "height", "width", "tall"}));
		if (!r.has("kind") || !r.has("wall") || !r.has("offset"))
			return makeError(StatusCode::kParseError, "scene: '", r.path(), "' needs kind, wall and offset");
		WAYWORD_RETURN_IF_ERROR(r.choice("kind", kClutterNames, c.kind));
		WAYWORD_RETURN_IF_ERROR(r.choice("wall", kWallNames, c.wall));
		WAYWORD_RETURN_IF_ERROR(r.number("offset", c.offset));
		WAYWORD_RETURN_IF_ERROR(r.number("height", c.height));
		WAYWORD_RETURN_IF_ERROR(r.number("width", c.width));
		return r.number("tall", c.tall);
	}));
	if (root.has("motion")) {
		MapReader r = root.child("motion");
		WAYWORD_RETURN_IF_ERROR(r.expectMap());
		WAYWORD_RETURN_IF_ERROR(r.allowOnly({"laps", "min_speed", "max_speed", "lateral_wander", "camera_height",
						     "pause_probability", "head_sweep_deg", "aim_distance"}));
		MotionSpec &m = scene.motion;
		WAYWORD_RETURN_IF_ERROR(r.number("laps", m.laps));
		WAYWORD_RETURN_IF_ERROR(r.number("min_speed", m.min_speed));
		WAYWORD_RETURN_IF_ERROR(r.number("max_speed", m.max_speed));
		WAYWORD_RETURN_IF_ERROR(r.number("lateral_wander", m.lateral_wander));
		WAYWORD_RETURN_IF_ERROR(r.number("camera_height", m.camera_height));
		WAYWORD_RETURN_IF_ERROR(r.number("pause_probability", m.pause_probability));
		WAYWORD_RETURN_IF_ERROR(r.number("head_sweep_deg", m.head_sweep_deg));
		WAYWORD_RETURN_IF_ERROR(r.number("aim_distance", m.aim_distance));
	}
	if (root.has("sensors")) {
		MapReader r = root.child("sensors");
		WAYWORD_RETURN_IF_ERROR(r.expectMap());
		WAYWORD_RETURN_IF_ERROR(r.allowOnly({"rgb", "depth", "imu", "vio"}));
		SensorSpec &s = scene.sensors;
		if (r.has("rgb")) {
			MapReader c = r.child("rgb");
			WAYWORD_RETURN_IF_ERROR(c.expectMap());
			WAYWORD_RETURN_IF_ERROR(c.allowOnly({"width", "height", "fx", "fy", "cx", "cy", "distortion", "rate",
							     "exposure_ms", "noise", "format"}));
			WAYWORD_RETURN_IF_ERROR(c.number("width", s.rgb.width));
			WAYWORD_RETURN_IF_ERROR(c.number("height", s.rgb.height));
			WAYWORD_RETURN_IF_ERROR(c.number("fx", s.rgb.fx));
			WAYWORD_RETURN_IF_ERROR(c.number("fy", s.rgb.fy));
			WAYWORD_RETURN_IF_ERROR(c.number("cx", s.rgb.cx));
			WAYWORD_RETURN_IF_ERROR(c.number("cy", s.rgb.cy));
			WAYWORD_RETURN_IF_ERROR(c.numbers("distortion", s.rgb.distortion));
			WAYWORD_RETURN_IF_ERROR(c.number("rate", s.rgb.rate));
			WAYWORD_RETURN_IF_ERROR(c.number("exposure_ms", s.rgb.exposure_ms));
			WAYWORD_RETURN_IF_ERROR(c.number("noise", s.rgb.noise));
			WAYWORD_RETURN_IF_ERROR(c.text("format", s.rgb.format));
		}
		if (r.has("depth")) {
			MapReader c = r.child("depth");
			WAYWORD_RETURN_IF_ERROR(c.expectMap());
			WAYWORD_RETURN_IF_ERROR(c.allowOnly({"width", "height", "fx", "fy", "cx", "cy", "rate", "scale",
							     "min_range", "max_range", "noise_at_1m", "grazing_limit_deg",
							     "dropout", "offset_from_rgb"}));
			WAYWORD_RETURN_IF_ERROR(c.number("width", s.depth.width));
			WAYWORD_RETURN_IF_ERROR(c.number("height", s.depth.height));
			WAYWORD_RETURN_IF_ERROR(c.number("fx", s.depth.fx));
			WAYWORD_RETURN_IF_ERROR(c.number("fy", s.depth.fy));
			WAYWORD_RETURN_IF_ERROR(c.number("cx", s.depth.cx));
			WAYWORD_RETURN_IF_ERROR(c.number("cy", s.depth.cy));
			WAYWORD_RETURN_IF_ERROR(c.number("rate", s.depth.rate));
			WAYWORD_RETURN_IF_ERROR(c.number("scale", s.depth.scale));
			WAYWORD_RETURN_IF_ERROR(c.number("min_range", s.depth.min_range));
			WAYWORD_RETURN_IF_ERROR(c.number("max_range", s.depth.max_range));
			WAYWORD_RETURN_IF_ERROR(c.number("noise_at_1m", s.depth.noise_at_1m));
			WAYWORD_RETURN_IF_ERROR(c.number("grazing_limit_deg", s.depth.grazing_limit_deg));
			WAYWORD_RETURN_IF_ERROR(c.number("dropout", s.depth.dropout));
			WAYWORD_RETURN_IF_ERROR(c.numbers("offset_from_rgb", s.depth.offset_from_rgb));
		}
		if (r.has("imu")) {
			MapReader c = r.child("imu");
			WAYWORD_RETURN_IF_ERROR(c.expectMap());
			WAYWORD_RETURN_IF_ERROR(c.allowOnly({"rate", "accel_noise", "gyro_noise", "accel_bias_walk",
							     "gyro_bias_walk", "accel_bias", "gyro_bias"}));
			WAYWORD_RETURN_IF_ERROR(c.number("rate", s.imu.rate));
			WAYWORD_RETURN_IF_ERROR(c.number("accel_noise", s.imu.accel_noise));
			WAYWORD_RETURN_IF_ERROR(c.number("gyro_noise", s.imu.gyro_noise));
			WAYWORD_RETURN_IF_ERROR(c.number("accel_bias_walk", s.imu.accel_bias_walk));
			WAYWORD_RETURN_IF_ERROR(c.number("gyro_bias_walk", s.imu.gyro_bias_walk));
			WAYWORD_RETURN_IF_ERROR(c.number("accel_bias", s.imu.accel_bias));
			WAYWORD_RETURN_IF_ERROR(c.number("gyro_bias", s.imu.gyro_bias));
		}
		if (r.has("vio")) {
			MapReader c = r.child("vio");
			WAYWORD_RETURN_IF_ERROR(c.expectMap());
			WAYWORD_RETURN_IF_ERROR(c.allowOnly({"rate", "drift_percent"}));
			WAYWORD_RETURN_IF_ERROR(c.number("rate", s.vio.rate));
			WAYWORD_RETURN_IF_ERROR(c.number("drift_percent", s.vio.drift_percent));
		}
	}
	return Status::ok();
}

} /* namespace */

Expected<Scene> loadScene(const std::string &path)
{
	cv::FileStorage fs;
	try {
		if (!fs.open(path, cv::FileStorage::READ))
			return makeError(StatusCode::kNotFound, path, ": cannot open scene file");
	} catch (const cv::Exception &e) {
		return makeError(StatusCode::kParseError, path, ": not valid YAML/JSON: ", e.err);
	}
	/* A file starts from the built-in scene's sensors and motion; lists it gives replace the defaults. */
	Scene scene = defaultScene();
	try {
		MapReader root(fs.root(), "");
		Status status = readScene(root, scene);
		if (!status)
			return status.prepend(path);
	} catch (const cv::Exception &e) {
		return makeError(StatusCode::kParseError, path, ": ", e.err);
	}
	Status valid = validateScene(scene);
	if (!valid)
		return valid.prepend(path);
	return scene;
}

Status writeScene(const std::string &path, const Scene &scene)
{
	try {
		cv::FileStorage fs(path, cv::FileStorage::WRITE);
		if (!fs.isOpened())
			return makeError(StatusCode::kIoError, path, ": cannot write scene file");
		fs.writeComment("Wayword simulated building (see docs/SIMULATOR.md). Lengths in metres.");
		fs << "layout" << "{" << "width" << scene.layout.width << "depth" << scene.layout.depth
		   << "corridor_width" << scene.layout.corridor_width << "height" << scene.layout.height << "}";
		fs << "walls" << "{";
		for (int i = 0; i < kWallCount; ++i)
			fs << kWallNames[i] << kFinishNames[static_cast<int>(scene.walls[static_cast<std::size_t>(i)])];
		fs << "}";
		fs << "signs" << "[";
		for (const SignSpec &s : scene.signs)
			fs << "{" << "text" << s.text << "wall" << wallName(s.wall) << "offset" << s.offset
			   << "height" << s.height << "letter_height" << s.letter_height << "font" << s.font
			   << "style" << kStyleNames[static_cast<int>(s.style)] << "kind" << kKindNames[static_cast<int>(s.kind)] << "}";
		fs << "]";
		fs << "doors" << "[";
		for (const DoorSpec &d : scene.doors)
			fs << "{" << "wall" << wallName(d.wall) << "offset" << d.offset << "width" << d.width << "height" << d.height << "}";
		fs << "]";
		fs << "clutter" << "[";
		for (const ClutterSpec &c : scene.clutter)
			fs << "{" << "kind" << kClutterNames[static_cast<int>(c.kind)] << "wall" << wallName(c.wall)
			   << "offset" << c.offset << "height" << c.height << "width" << c.width << "tall" << c.tall << "}";
		fs << "]";
		const MotionSpec &m = scene.motion;
		fs << "motion" << "{" << "laps" << m.laps << "min_speed" << m.min_speed << "max_speed" << m.max_speed
		   << "lateral_wander" << m.lateral_wander << "camera_height" << m.camera_height
		   << "pause_probability" << m.pause_probability << "head_sweep_deg" << m.head_sweep_deg
		   << "aim_distance" << m.aim_distance << "}";
		const SensorSpec &s = scene.sensors;
		fs << "sensors" << "{";
		fs << "rgb" << "{" << "width" << s.rgb.width << "height" << s.rgb.height << "fx" << s.rgb.fx << "fy" << s.rgb.fy
		   << "cx" << s.rgb.cx << "cy" << s.rgb.cy << "distortion" << "[:";
		for (double k : s.rgb.distortion)
			fs << k;
		fs << "]" << "rate" << s.rgb.rate << "exposure_ms" << s.rgb.exposure_ms << "noise" << s.rgb.noise
		   << "format" << s.rgb.format << "}";
		fs << "depth" << "{" << "width" << s.depth.width << "height" << s.depth.height << "fx" << s.depth.fx
		   << "fy" << s.depth.fy << "cx" << s.depth.cx << "cy" << s.depth.cy << "rate" << s.depth.rate
		   << "scale" << s.depth.scale << "min_range" << s.depth.min_range << "max_range" << s.depth.max_range
		   << "noise_at_1m" << s.depth.noise_at_1m << "grazing_limit_deg" << s.depth.grazing_limit_deg
		   << "dropout" << s.depth.dropout << "offset_from_rgb" << "[:";
		for (double v : s.depth.offset_from_rgb)
			fs << v;
		fs << "]" << "}";
		fs << "imu" << "{" << "rate" << s.imu.rate << "accel_noise" << s.imu.accel_noise << "gyro_noise" << s.imu.gyro_noise
		   << "accel_bias_walk" << s.imu.accel_bias_walk << "gyro_bias_walk" << s.imu.gyro_bias_walk
		   << "accel_bias" << s.imu.accel_bias << "gyro_bias" << s.imu.gyro_bias << "}";
		fs << "vio" << "{" << "rate" << s.vio.rate << "drift_percent" << s.vio.drift_percent << "}";
		fs << "}";
	} catch (const cv::Exception &e) {
		return makeError(StatusCode::kIoError, path, ": writing the scene failed: ", e.err);
	}
	return Status::ok();
}

} /* namespace wayword::hal::sim */
