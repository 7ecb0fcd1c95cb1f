#pragma once
// Palettes for pixel art (--palette FILE): GIMP palettes (.gpl) and plain hex lists (one
// colour a line, "#rrggbb" or "rrggbb", as Lospec and Aseprite export them).
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace lw {

// Colours in file order, linear RGB. A .gpl file starts with "GIMP Palette"; its "Name:" and
// "Columns:" lines and lines starting with '#' are skipped, every other line is "R G B [name]"
// with 0..255 integers. Otherwise each non-empty line is a hex colour; lines starting with ';'
// or "//" are comments. Throws InputError "FILE:LINE: ..." for a bad line, an unreadable file,
// an empty palette, or over 256 colours.
std::vector<glm::vec3> parse_palette(const std::string& text, const std::string& file);
std::vector<glm::vec3> read_palette_file(const std::filesystem::path& path);

}  // namespace lw
