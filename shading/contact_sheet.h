#pragma once
// A contact sheet: images scaled to one cell width, laid out in a grid, each labelled.
#include <string>
#include <vector>

#include "shading/image.h"

namespace lw {

// Scales an image to the given width (height keeps the aspect) by area averaging in linear
// light, so thin lines fade instead of breaking up.
Image resize_to_width(const Image& image, int width);

// Cells of cell_width pixels in `columns` columns on white, label under each image.
Image contact_sheet(const std::vector<Image>& images, const std::vector<std::string>& labels, int columns,
                    int cell_width);

}  // namespace lw
