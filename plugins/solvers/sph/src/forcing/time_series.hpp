#pragma once
// A time series from a CSV file, the form offshore models' gauge outputs and
// laboratory paddle records are handed over in: one sample a line,
// `t,value[,value...]` (commas; blanks around fields ignored), `#` starts a
// comment, an optional first line of column names. Times must increase
// strictly and every value be a finite number; anything else is an
// InputError naming the file and the line.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace cmd::sph {

class TimeSeries {
public:
    TimeSeries() = default;
    // `min_values` .. `max_values` values after t on every line (all lines
    // alike); `what` names the case key for messages ("inflow.sea.series").
    static TimeSeries read(const std::filesystem::path& file, int min_values, int max_values,
                           const std::string& what);
    // From samples (tests, built-in laws): t increasing, values[c][k].
    static TimeSeries from_samples(std::vector<double> t, std::vector<std::vector<double>> values,
                                   std::string name = "(built in)");

    const std::string& file() const { return file_; }
    std::size_t size() const { return t_.size(); }
    int columns() const { return static_cast<int>(v_.size()); }
    double start() const { return t_.front(); }
    double end() const { return t_.back(); }
    // The file's line of the last sample (for messages).
    int last_line() const { return lines_.empty() ? 0 : lines_.back(); }
    int first_line() const { return lines_.empty() ? 0 : lines_.front(); }
    // Column c (0: the first value after t) at time `t`: linear between
    // samples, the end values outside [start, end].
    double at(int c, double t) const;
    // Smallest and largest value of column c.
    double min(int c) const;
    double max(int c) const;
    // A short fingerprint of the samples (restart checks that a continued
    // run reads the series its checkpoint was made with).
    std::uint64_t fingerprint() const;

private:
    std::string file_;
    std::vector<double> t_;
    std::vector<std::vector<double>> v_;
    std::vector<int> lines_;
};

}  // namespace cmd::sph
