#include "wayword/hal/sim/world.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include <opencv2/freetype.hpp>
#include <opencv2/imgproc.hpp>

namespace wayword::hal::sim {

namespace {

constexpr double kWallTexelsPerMetre = 200.0;
constexpr double kSignTexelsPerMetre = 1200.0;
constexpr double kDecalLift = 0.01; /* plates stand 1 cm off the wall */

bool powerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }

/* Wraps an axis only where asked and where its size allows masking. */
Texture withMips(cv::Mat base, double texelsPerMetre, bool repeat)
{
	Texture texture;
	texture.texels_per_metre = texelsPerMetre;
	texture.repeat_u = repeat && powerOfTwo(base.cols);
	texture.repeat_v = repeat && powerOfTwo(base.rows);
	texture.levels.push_back(base);
	while (texture.levels.back().cols > 8 && texture.levels.back().rows > 8) {
		cv::Mat next;
		cv::pyrDown(texture.levels.back(), next);
		texture.levels.push_back(next);
	}
	return texture;
}

/* Adds low- and high-frequency noise, as paint and plaster have. */
void addNoise(cv::Mat &image, cv::RNG &rng, double fine, double coarse)
{
	cv::Mat noise(image.size(), CV_32FC1);
	rng.fill(noise, cv::RNG::NORMAL, 0.0, fine);
	cv::Mat blotches(std::max(2, image.rows / 24), std::max(2, image.cols / 24), CV_32FC1);
	rng.fill(blotches, cv::RNG::NORMAL, 0.0, coarse);
	cv::Mat coarseUp;
	cv::resize(blotches, coarseUp, image.size(), 0, 0, cv::INTER_CUBIC);
	noise += coarseUp;
	cv::Mat channels[3];
	cv::split(image, channels);
	for (cv::Mat &channel : channels) {
		cv::Mat f;
		channel.convertTo(f, CV_32F);
		f += noise;
		f.convertTo(channel, CV_8U);
	}
	cv::merge(channels, 3, image);
}

cv::Mat paintedWall(cv::RNG &rng, double height, cv::Scalar paint)
{
	const int w = 512; /* 2.56 m period: a power of two, so look-ups wrap with a mask */
	const int h = static_cast<int>(height * kWallTexelsPerMetre);
	cv::Mat image(h, w, CV_8UC3, paint);
	addNoise(image, rng, 3.0, 5.0);
	/* A panel seam every 1.2 m and a skirting board. */
	for (int x : {0, w / 2})
		cv::line(image, {x + 1, 0}, {x + 1, h}, paint * 0.78, 2);
	cv::rectangle(image, {0, h - static_cast<int>(0.1 * kWallTexelsPerMetre)}, {w, h}, cv::Scalar(60, 62, 70), cv::FILLED);
	cv::line(image, {0, h - static_cast<int>(0.1 * kWallTexelsPerMetre)}, {w, h - static_cast<int>(0.1 * kWallTexelsPerMetre)},
		 cv::Scalar(40, 40, 45), 2);
	return image;
}

cv::Mat brickWall(cv::RNG &rng, double height)
{
	const double brickW = 0.215, brickH = 0.065, mortar = 0.01;
	const int w = 256;
	const int h = static_cast<int>(height * kWallTexelsPerMetre);
	cv::Mat image(h, w, CV_8UC3, cv::Scalar(170, 175, 180));
	const double t = kWallTexelsPerMetre;
	int row = 0;
	for (double y = 0; y < height; y += brickH + mortar, ++row) {
		const double shift = (row % 2) * brickW / 2;
		for (double x = -brickW; x < 256 / kWallTexelsPerMetre + brickW; x += brickW + mortar) {
			const cv::Scalar colour(40 + rng.uniform(0, 30), 60 + rng.uniform(0, 30), 130 + rng.uniform(0, 50));
			cv::rectangle(image, cv::Point(static_cast<int>((x + shift) * t), static_cast<int>(y * t)),
				      cv::Point(static_cast<int>((x + shift + brickW) * t), static_cast<int>((y + brickH) * t)),
				      colour, cv::FILLED);
		}
	}
	addNoise(image, rng, 6.0, 4.0);
	return image;
}

cv::Mat tiledWall(cv::RNG &rng, double height)
{
	const int w = 256;
	const int h = static_cast<int>(height * kWallTexelsPerMetre);
	cv::Mat image(h, w, CV_8UC3, cv::Scalar(225, 228, 226));
	const int tile = 32; /* 16 cm tiles */
	for (int x = 0; x < w; x += tile)
		cv::line(image, {x, 0}, {x, h}, cv::Scalar(150, 150, 150), 2);
	for (int y = 0; y < h; y += tile)
		cv::line(image, {0, y}, {w, y}, cv::Scalar(150, 150, 150), 2);
	addNoise(image, rng, 2.0, 3.0);
	return image;
}

cv::Mat floorTiles(cv::RNG &rng)
{
	const int size = 256; /* 1.28 m: two 64 cm tiles */
	cv::Mat image(size, size, CV_8UC3);
	const int tile = size / 2;
	for (int ty = 0; ty < 2; ++ty)
		for (int tx = 0; tx < 2; ++tx) {
			const int shade = (tx + ty) % 2 ? 150 : 175;
			cv::rectangle(image, {tx * tile, ty * tile}, {(tx + 1) * tile, (ty + 1) * tile},
				      cv::Scalar(shade - 10, shade, shade + 8), cv::FILLED);
		}
	addNoise(image, rng, 9.0, 4.0); /* terrazzo speckle */
	for (int x : {0, tile})
		cv::line(image, {x, 0}, {x, size}, cv::Scalar(90, 90, 90), 2);
	for (int y : {0, tile})
		cv::line(image, {0, y}, {size, y}, cv::Scalar(90, 90, 90), 2);
	return image;
}

cv::Mat ceilingPanels(cv::RNG &rng)
{
	const int size = 512; /* 2.56 m, one light panel */
	cv::Mat image(size, size, CV_8UC3, cv::Scalar(232, 234, 236));
	addNoise(image, rng, 4.0, 2.0);
	const int panel = size / 4;
	for (int i = 0; i <= 4; ++i) {
		cv::line(image, {i * panel, 0}, {i * panel, size}, cv::Scalar(170, 170, 175), 3);
		cv::line(image, {0, i * panel}, {size, i * panel}, cv::Scalar(170, 170, 175), 3);
	}
	/* One light panel per 2.4 m square. */
	cv::rectangle(image, {panel + 6, panel + 6}, {2 * panel - 6, 3 * panel - 6}, cv::Scalar(255, 255, 255), cv::FILLED);
	return image;
}

cv::Mat woodDoor(cv::RNG &rng, double width, double height)
{
	const int w = static_cast<int>(width * kWallTexelsPerMetre);
	const int h = static_cast<int>(height * kWallTexelsPerMetre);
	cv::Mat image(h, w, CV_8UC3, cv::Scalar(50, 95, 140));
	for (int x = 0; x < w; x += 3)
		cv::line(image, {x, 0}, {x + rng.uniform(-4, 4), h}, cv::Scalar(40 + rng.uniform(0, 25), 80 + rng.uniform(0, 25), 125 + rng.uniform(0, 30)), 1);
	addNoise(image, rng, 3.0, 3.0);
	cv::rectangle(image, {0, 0}, {w - 1, h - 1}, cv::Scalar(30, 50, 70), 6);
	const cv::Point handle(static_cast<int>(w * 0.85), static_cast<int>(h * 0.5));
	cv::rectangle(image, handle - cv::Point(6, 20), handle + cv::Point(6, 20), cv::Scalar(180, 180, 185), cv::FILLED);
	return image;
}

/* Cork with pinned notes of tiny scribbled text: text-like clutter no lexicon has. */
cv::Mat bulletinBoard(cv::RNG &rng, double width, double height)
{
	const int w = static_cast<int>(width * kWallTexelsPerMetre * 2);
	const int h = static_cast<int>(height * kWallTexelsPerMetre * 2);
	cv::Mat image(h, w, CV_8UC3, cv::Scalar(70, 120, 165));
	addNoise(image, rng, 14.0, 6.0);
	cv::rectangle(image, {0, 0}, {w - 1, h - 1}, cv::Scalar(60, 70, 80), 12);
	for (int n = 0; n < 9; ++n) {
		const int nw = rng.uniform(w / 6, w / 3), nh = rng.uniform(h / 6, h / 3);
		const int x = rng.uniform(12, w - nw - 12), y = rng.uniform(12, h - nh - 12);
		const cv::Scalar paper = n % 3 == 0 ? cv::Scalar(170, 240, 250) : cv::Scalar(245, 245, 245);
		cv::rectangle(image, {x, y}, {x + nw, y + nh}, paper, cv::FILLED);
		for (int line = y + 14; line < y + nh - 6; line += 12) {
			std::string scribble;
			for (int c = 0; c < nw / 9; ++c)
				scribble += rng.uniform(0, 6) == 0 ? ' ' : static_cast<char>('a' + rng.uniform(0, 26));
			cv::putText(image, scribble, {x + 4, line}, cv::FONT_HERSHEY_PLAIN, 0.7, cv::Scalar(60, 40, 30), 1, cv::LINE_AA);
		}
		cv::circle(image, {x + nw / 2, y + 5}, 4, cv::Scalar(30, 30, 200), cv::FILLED);
	}
	return image;
}

cv::Mat fencePanel(double width, double height)
{
	const int w = static_cast<int>(width * kWallTexelsPerMetre * 2);
	const int h = static_cast<int>(height * kWallTexelsPerMetre * 2);
	cv::Mat image(h, w, CV_8UC3, cv::Scalar(200, 205, 205));
	for (int x = 0; x < w; x += 18)
		cv::line(image, {x, 0}, {x, h}, cv::Scalar(70, 75, 80), 4);
	for (int y = 0; y < h; y += 18)
		cv::line(image, {0, y}, {w, y}, cv::Scalar(70, 75, 80), 4);
	return image;
}

cv::Mat extinguisherBox(double width, double height)
{
	const int w = static_cast<int>(width * kWallTexelsPerMetre * 2);
	const int h = static_cast<int>(height * kWallTexelsPerMetre * 2);
	cv::Mat image(h, w, CV_8UC3, cv::Scalar(30, 30, 190));
	cv::rectangle(image, {8, 8}, {w - 9, h - 9}, cv::Scalar(235, 235, 235), 6);
	cv::rectangle(image, {w / 4, h / 6}, {3 * w / 4, 5 * h / 6}, cv::Scalar(20, 20, 140), cv::FILLED);
	return image;
}

/* A text plate, plus the tight box (texels) of its glyphs. */
Status signTexture(const SignSpec &sign, cv::Ptr<cv::freetype::FreeType2> &font, cv::Mat &plate, cv::Rect &glyphs)
{
	const double tpm = kSignTexelsPerMetre;
	/* The font height parameter is the em size; caps are about 0.72 of it. */
	const int fontHeight = std::max(8, static_cast<int>(std::lround(sign.letter_height * tpm / 0.72)));
	int baseline = 0;
	const cv::Size size = font->getTextSize(sign.text, fontHeight, -1, &baseline);
	const int margin = static_cast<int>(sign.letter_height * tpm * 0.5);
	/*
	 * Draw on a generous canvas, find the inked box, then cut the plate around it
	 * with a margin: the glyph box is exact whatever the font's metrics say.
	 */
	const int canvasW = size.width + 4 * margin;
	const int canvasH = 3 * (size.height + baseline) + 4 * margin;
	/* FreeType2::putText draws into 3-channel images only. */
	cv::Mat canvasColour(canvasH, canvasW, CV_8UC3, cv::Scalar(0, 0, 0));
	font->putText(canvasColour, sign.text, {2 * margin, 2 * margin + size.height + baseline}, fontHeight,
		      cv::Scalar(255, 255, 255), -1, cv::LINE_AA, false);
	cv::Mat canvas;
	cv::cvtColor(canvasColour, canvas, cv::COLOR_BGR2GRAY);
	std::vector<cv::Point> inked;
	cv::findNonZero(canvas > 96, inked);
	if (inked.empty())
		return makeError(StatusCode::kInvalidArgument, "sign '", sign.text, "': font ", sign.font, " drew nothing");
	const cv::Rect tight = cv::boundingRect(inked);
	const cv::Rect cut = cv::Rect(tight.x - margin, tight.y - margin, tight.width + 2 * margin, tight.height + 2 * margin) &
			     cv::Rect(0, 0, canvasW, canvasH);
	cv::Mat mask = canvas(cut);
	glyphs = cv::Rect(tight.x - cut.x, tight.y - cut.y, tight.width, tight.height);
	const int w = cut.width, h = cut.height;
	const bool light = sign.style == SignStyle::kLightOnDark;
	const cv::Scalar background = light ? cv::Scalar(90, 50, 20) : cv::Scalar(235, 240, 240);
	const cv::Scalar ink = light ? cv::Scalar(245, 245, 245) : cv::Scalar(25, 25, 25);
	plate.create(h, w, CV_8UC3);
	plate.setTo(background);
	cv::Mat inkImage(h, w, CV_8UC3, ink);
	cv::Mat alpha;
	cv::cvtColor(mask, alpha, cv::COLOR_GRAY2BGR);
	alpha.convertTo(alpha, CV_32FC3, 1.0 / 255);
	cv::Mat plateF, inkF;
	plate.convertTo(plateF, CV_32FC3);
	inkImage.convertTo(inkF, CV_32FC3);
	cv::Mat blended = plateF.mul(cv::Scalar::all(1.0) - alpha) + inkF.mul(alpha);
	blended.convertTo(plate, CV_8UC3);
	cv::rectangle(plate, {0, 0}, {w - 1, h - 1}, light ? cv::Scalar(130, 130, 130) : cv::Scalar(175, 175, 175), 3);
	return Status::ok();
}

} /* namespace */

WallSegment wallSegment(const Layout &layout, WallId wall)
{
	const double W = layout.width, D = layout.depth, c = layout.corridor_width;
	WallSegment s;
	switch (wall) {
	case WallId::kOuterSouth: s.a = {W, 0}; s.b = {0, 0}; break;
	case WallId::kOuterEast: s.a = {W, D}; s.b = {W, 0}; break;
	case WallId::kOuterNorth: s.a = {0, D}; s.b = {W, D}; break;
	case WallId::kOuterWest: s.a = {0, 0}; s.b = {0, D}; break;
	case WallId::kInnerSouth: s.a = {c, c}; s.b = {W - c, c}; break;
	case WallId::kInnerEast: s.a = {W - c, c}; s.b = {W - c, D - c}; break;
	case WallId::kInnerNorth: s.a = {W - c, D - c}; s.b = {c, D - c}; break;
	case WallId::kInnerWest: s.a = {c, D - c}; s.b = {c, c}; break;
	}
	const Eigen::Vector2d d = s.b - s.a;
	s.length = d.norm();
	s.normal = Eigen::Vector2d(d.y(), -d.x()) / s.length;
	return s;
}

Expected<std::string> fontPath(const std::string &font)
{
	for (const char *dir : {"/usr/share/fonts/truetype/liberation2/", "/usr/share/fonts/truetype/liberation/",
				"/usr/share/fonts/truetype/dejavu/"}) {
		const std::string path = std::string(dir) + font + ".ttf";
		std::error_code ec;
		if (std::filesystem::exists(path, ec))
			return path;
	}
	return makeError(StatusCode::kNotFound, "font '", font,
			 "' not found under /usr/share/fonts/truetype (install fonts-liberation2 and fonts-dejavu-core)");
}

Expected<World> World::build(const Scene &scene, std::uint64_t seed)
{
	WAYWORD_RETURN_IF_ERROR(validateScene(scene));
	World world;
	world.scene_ = scene;
	cv::RNG rng(seed * 7919 + 17);
	const Layout &layout = scene.layout;
	const double H = layout.height;

	auto addTexture = [&world](cv::Mat image, double tpm, bool repeat) {
		world.textures_.push_back(withMips(std::move(image), tpm, repeat));
		return static_cast<int>(world.textures_.size() - 1);
	};
	auto addSurface = [&world](Surface s) {
		s.id = static_cast<std::uint16_t>(world.surfaces_.size() + 1);
		world.surfaces_.push_back(s);
		return s.id;
	};
	/* A rectangle on a wall: centre offset along the wall and height, lifted off it. */
	auto onWall = [&layout](WallId wall, double offset, double centreHeight, double width, double height, double lift) {
		const WallSegment seg = wallSegment(layout, wall);
		const Eigen::Vector2d dir = (seg.b - seg.a) / seg.length;
		const Eigen::Vector2d left = seg.a + dir * (offset - width / 2) + seg.normal * lift;
		Surface s;
		s.origin = Eigen::Vector3d(left.x(), left.y(), centreHeight + height / 2);
		s.right = Eigen::Vector3d(dir.x(), dir.y(), 0.0);
		s.down = Eigen::Vector3d(0, 0, -1);
		s.width = width;
		s.height = height;
		return s;
	};

	const cv::Scalar paints[] = {cv::Scalar(200, 214, 222), cv::Scalar(190, 200, 205), cv::Scalar(170, 200, 215)};
	for (int i = 0; i < kWallCount; ++i) {
		const WallId wall = static_cast<WallId>(i);
		const WallFinish finish = scene.walls[static_cast<std::size_t>(i)];
		cv::Mat image = finish == WallFinish::kBrick   ? brickWall(rng, H)
				: finish == WallFinish::kTiles ? tiledWall(rng, H)
							       : paintedWall(rng, H, paints[i % 3]);
		const int texture = addTexture(image, kWallTexelsPerMetre, true);
		const WallSegment seg = wallSegment(layout, wall);
		Surface s = onWall(wall, seg.length / 2, H / 2, seg.length, H, 0.0);
		s.texture = texture;
		s.texel_origin = {rng.uniform(0.0, 400.0), 0.0};
		addSurface(s);
	}

	/* Floor and ceiling: four strips each around the inner block. */
	const int floorTexture = addTexture(floorTiles(rng), kWallTexelsPerMetre, true);
	const int ceilingTexture = addTexture(ceilingPanels(rng), kWallTexelsPerMetre, true);
	const double W = layout.width, D = layout.depth, c = layout.corridor_width;
	const std::array<std::array<double, 4>, 4> strips = {{{0, 0, W, c}, {0, D - c, W, D}, {0, c, c, D - c}, {W - c, c, W, D - c}}};
	for (const auto &r : strips) {
		Surface floor;
		/* Seen from above: right = +x, down = -y, so the normal is +z. */
		floor.origin = {r[0], r[3], 0.0};
		floor.right = {1, 0, 0};
		floor.down = {0, -1, 0};
		floor.width = r[2] - r[0];
		floor.height = r[3] - r[1];
		floor.texture = floorTexture;
		floor.texel_origin = {r[0] * kWallTexelsPerMetre, (D - r[3]) * kWallTexelsPerMetre};
		addSurface(floor);
		Surface ceiling;
		/* Seen from below: right = +x, down = +y, normal -z. */
		ceiling.origin = {r[0], r[1], H};
		ceiling.right = {1, 0, 0};
		ceiling.down = {0, 1, 0};
		ceiling.width = r[2] - r[0];
		ceiling.height = r[3] - r[1];
		ceiling.texture = ceilingTexture;
		ceiling.texel_origin = {r[0] * kWallTexelsPerMetre, r[1] * kWallTexelsPerMetre};
		addSurface(ceiling);
	}

	for (const DoorSpec &door : scene.doors) {
		Surface s = onWall(door.wall, door.offset, door.height / 2, door.width, door.height, 0.005);
		s.texture = addTexture(woodDoor(rng, door.width, door.height), kWallTexelsPerMetre, false);
		addSurface(s);
	}
	for (const ClutterSpec &item : scene.clutter) {
		cv::Mat image;
		double tpm = kWallTexelsPerMetre * 2;
		switch (item.kind) {
		case ClutterKind::kBulletinBoard: image = bulletinBoard(rng, item.width, item.tall); break;
		case ClutterKind::kExtinguisherBox: image = extinguisherBox(item.width, item.tall); break;
		case ClutterKind::kBrickPanel: image = brickWall(rng, item.tall); tpm = kWallTexelsPerMetre; break;
		case ClutterKind::kFencePanel: image = fencePanel(item.width, item.tall); break;
		}
		Surface s = onWall(item.wall, item.offset, item.height, item.width, item.tall,
				   item.kind == ClutterKind::kExtinguisherBox ? 0.12 : 0.008);
		s.texture = addTexture(image, tpm, item.kind == ClutterKind::kBrickPanel);
		addSurface(s);
	}

	std::map<std::string, cv::Ptr<cv::freetype::FreeType2>> fonts;
	for (std::size_t i = 0; i < scene.signs.size(); ++i) {
		const SignSpec &sign = scene.signs[i];
		cv::Ptr<cv::freetype::FreeType2> &font = fonts[sign.font];
		if (!font) {
			Expected<std::string> path = fontPath(sign.font);
			if (!path)
				return path.status();
			try {
				font = cv::freetype::createFreeType2();
				font->loadFontData(*path, 0);
			} catch (const cv::Exception &e) {
				return makeError(StatusCode::kIoError, *path, ": cannot load font: ", e.err);
			}
		}
		cv::Mat plate;
		cv::Rect glyphs;
		WAYWORD_RETURN_IF_ERROR(signTexture(sign, font, plate, glyphs));
		const double width = plate.cols / kSignTexelsPerMetre;
		const double height = plate.rows / kSignTexelsPerMetre;
		Surface s = onWall(sign.wall, sign.offset, sign.height, width, height, kDecalLift);
		s.texture = addTexture(plate, kSignTexelsPerMetre, false);
		s.sign = static_cast<int>(i);
		const std::uint16_t id = addSurface(s);

		WordBox box;
		box.sign = static_cast<int>(i);
		box.text = sign.text;
		box.surface = id;
		auto at = [&s](double tx, double ty) {
			return Eigen::Vector3d(s.origin + s.right * (tx / kSignTexelsPerMetre) + s.down * (ty / kSignTexelsPerMetre));
		};
		box.corners = {at(glyphs.x, glyphs.y), at(glyphs.x + glyphs.width, glyphs.y),
			       at(glyphs.x + glyphs.width, glyphs.y + glyphs.height), at(glyphs.x, glyphs.y + glyphs.height)};
		box.centre = (box.corners[0] + box.corners[2]) / 2;
		box.normal = s.normal();
		box.width = glyphs.width / kSignTexelsPerMetre;
		box.height = glyphs.height / kSignTexelsPerMetre;
		world.words_.push_back(box);
	}
	return world;
}

} /* namespace wayword::hal::sim */
