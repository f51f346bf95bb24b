// CLI11 wiring of `rall demo`, `rall embed` and `rall radar-to-cart`.
#include <memory>

#include "cli_registry.hpp"
#include "commands/commands.hpp"

namespace rall::tools {

std::vector<RegisteredCommand> register_example_commands(CLI::App& app) {
  auto em = std::make_shared<EmbedArgs>();
  auto* embed = app.add_subcommand("embed", "Run the embedding networks on a scan and a map image");
  embed->add_option("--weights", em->weights, "safetensors weights (official names)")
      ->required()
      ->check(CLI::ExistingFile);
  embed->add_option("--scan", em->scan, "8-bit radar image, sides divisible by 16")
      ->required()
      ->check(CLI::ExistingFile);
  embed->add_option("--map", em->map, "8-bit map image, sides divisible by 16")
      ->required()
      ->check(CLI::ExistingFile);
  embed->add_option("--out", em->out, "Output folder for the four .npy files")->required();
  embed->add_option("--threads", em->threads, "CPU threads")->capture_default_str();

  auto demo = std::make_shared<DemoArgs>();
  auto* demo_cmd = app.add_subcommand(
      "demo", "The built-in main job: procedural world, simulated radar, report (no downloads)");
  demo_cmd->add_option("--out", demo->out, "Output folder")->capture_default_str();
  demo_cmd->add_option("--seed", demo->seed, "Random seed")->capture_default_str();
  demo_cmd->add_option("--frames", demo->frames, "Frames at 4 Hz (300 or more)")
      ->capture_default_str();
  demo_cmd->add_option("--threads", demo->threads, "Render and torch threads")
      ->capture_default_str();
  add_precision_option(demo_cmd, demo->precision, demo->conv_kernel);
  demo_cmd->add_flag("--quiet", demo->quiet, kQuietHelp);
  demo_cmd->add_option("--weights", demo->weights,
                       "Model for the localization (default: the committed quick model)");

  auto rc = std::make_shared<RadarToCartArgs>();
  auto* radar_to_cart =
      app.add_subcommand("radar-to-cart", "Convert a polar radar scan to a cartesian 8-bit PNG");
  radar_to_cart
      ->add_option("--input", rc->input, "RobotCar PNG, MulRan polar PNG or MulRan ray CSV")
      ->required()
      ->check(CLI::ExistingFile);
  radar_to_cart->add_option("--size", rc->size, "Output width and height in pixels")
      ->capture_default_str()
      ->check(CLI::Range(1, 16384));
  radar_to_cart->add_option("--res", rc->res, "Output resolution in metres per pixel")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  radar_to_cart->add_option("--out", rc->out, "Output PNG (written atomically)")->required();
  radar_to_cart
      ->add_option("--format", rc->format, "robotcar | mulran-polar | mulran-ray (default: detect)")
      ->check(CLI::IsMember({"robotcar", "mulran-polar", "mulran-ray"}));
  radar_to_cart->add_option("--sampling", rc->sampling, "bilinear | nearest")
      ->capture_default_str()
      ->check(CLI::IsMember({"bilinear", "nearest"}));
  radar_to_cart
      ->add_option("--range-res", rc->range_res,
                   "Metres per range bin (default: 0.0432 RobotCar, 0.05952 MulRan)")
      ->check(CLI::PositiveNumber);
  radar_to_cart->add_option("--gain", rc->gain, "Multiply intensities (saturating), for viewing")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  return {{embed, [em] { return run_embed(*em); }},
          {demo_cmd, [demo] { return run_demo(*demo); }},
          {radar_to_cart, [rc] { return run_radar_to_cart(*rc); }}};
}

}  // namespace rall::tools
