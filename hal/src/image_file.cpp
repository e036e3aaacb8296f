#include "image_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace wayword::hal {

Status readFileInto(const std::string &path, std::vector<std::uint8_t> &buffer, std::size_t &size)
{
	std::unique_ptr<std::FILE, int (*)(std::FILE *)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
	if (!file)
		return makeError(StatusCode::kNotFound, path, ": cannot open: ", std::strerror(errno));
	if (std::fseek(file.get(), 0, SEEK_END) != 0)
		return makeError(StatusCode::kIoError, path, ": cannot seek");
	const long length = std::ftell(file.get());
	if (length < 0)
		return makeError(StatusCode::kIoError, path, ": cannot tell size");
	std::rewind(file.get());
	size = static_cast<std::size_t>(length);
	if (buffer.size() < size)
		buffer.resize(size);
	if (size > 0 && std::fread(buffer.data(), 1, size, file.get()) != size)
		return makeError(StatusCode::kIoError, path, ": short read");
	return Status::ok();
}

bool pngHeader(const std::uint8_t *data, std::size_t size, int &bitDepth, int &colourType,
	       int &width, int &height)
{
	static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
	if (size < 33 || std::memcmp(data, kSignature, 8) != 0 || std::memcmp(data + 12, "IHDR", 4) != 0)
		return false;
	auto be32 = [data](std::size_t at) {
		return static_cast<int>((std::uint32_t{data[at]} << 24) | (std::uint32_t{data[at + 1]} << 16) |
					(std::uint32_t{data[at + 2]} << 8) | std::uint32_t{data[at + 3]});
	};
	width = be32(16);
	height = be32(20);
	bitDepth = data[24];
	colourType = data[25];
	return true;
}

} /* namespace wayword::hal */
