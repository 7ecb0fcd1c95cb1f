// `linework montage IMAGES... -o SHEET.png`: a labelled contact sheet of renders.
#include <memory>

#include "apps/commands.h"
#include "shading/contact_sheet.h"
#include "shading/image.h"

namespace lw {

namespace {
struct MontageArgs {
  std::vector<std::string> inputs, labels;
  std::string output;
  int columns = 3;
  int cell_width = 640;
};
}  // namespace

void add_montage_command(CLI::App& app) {
  auto args = std::make_shared<MontageArgs>();
  CLI::App* cmd = app.add_subcommand("montage", "Lay out images in a labelled grid (a contact sheet).");
  cmd->add_option("images", args->inputs, "Images to lay out, in order")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "Output image (.png, .tif, .jpg)")->required();
  cmd->add_option("--labels", args->labels, "Labels, one per image (default: file names)");
  cmd->add_option("--columns", args->columns, "Images per row (default 3)")->check(CLI::Range(1, 64));
  cmd->add_option("--cell-width", args->cell_width, "Width of each image in pixels (default 640)")
      ->check(CLI::Range(16, 8192));
  cmd->callback([args]() {
    std::vector<Image> images;
    std::vector<std::string> labels = args->labels;
    for (std::size_t i = 0; i < args->inputs.size(); ++i) {
      images.push_back(read_image(args->inputs[i]));
      if (labels.size() <= i) labels.push_back(std::filesystem::path(args->inputs[i]).stem().string());
    }
    ImageWriteOptions write;
    write.alpha = false;
    write_image(contact_sheet(images, labels, args->columns, args->cell_width), args->output, write);
  });
}

}  // namespace lw
