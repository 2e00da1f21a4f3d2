#include "gnuplot.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace nkr {

void run_gnuplot(const std::string& script) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string path = (dir / ("nk_gnuplot_" + std::to_string(::getpid()) + ".gp")).string();
  const std::string log = path + ".log";
  std::ofstream(path) << script;
  const int rc = std::system(("gnuplot " + path + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  const std::string complaint((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(path), std::filesystem::remove(log);
  if (rc != 0)
    throw std::runtime_error(complaint.find("not found") != std::string::npos || rc == 127 * 256
                                 ? "gnuplot is not installed (apt-get install gnuplot-nox)"
                                 : "gnuplot failed: " + complaint);
}

void label_image(const std::string& png_in, const std::string& png_out, int width, int height, int band, int columns,
                 const std::vector<std::string>& labels) {
  std::string s = "set terminal pngcairo size " + std::to_string(width) + "," + std::to_string(height + band) +
                  " background rgb 'black'\nset output '" + png_out +
                  "'\nset margins 0,0,0,0\nunset border\nunset tics\nunset key\n" +
                  "set xrange [0:" + std::to_string(width) + "]\nset yrange [0:" + std::to_string(height + band) +
                  "]\n";
  // Each label's first line sits near the top of the band; further lines run down towards the image.
  for (size_t k = 0; k < labels.size(); ++k) {
    std::string text;
    for (char c : labels[k]) text += c == '\n' ? std::string("\\n") : c == '"' ? std::string("'") : std::string(1, c);
    const double x = (k + 0.5) * width / columns;
    s += "set label " + std::to_string(k + 1) + " \"" + text + "\" at " + std::to_string(x) + "," +
         std::to_string(height + band - 12) + " center tc rgb 'white' font ',10'\n";
  }
  s += "plot '" + png_in + "' binary filetype=png dx=1 dy=1 with rgbimage\n";
  run_gnuplot(s);
}

}  // namespace nkr
