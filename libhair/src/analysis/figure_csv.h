#pragma once
// Internal to libhair's .cpp files: the long CSV table of figures that the statistics and
// comparison writers share (statistics_export.cpp: scope,wisp_id,figure,index,value;
// comparison_export.cpp: scope,figure,index,value), so that both write their cells alike.

#include <cstdint>
#include <string>

#include "hair/analysis/hair_statistics.h"
#include "hair/base/text.h"

namespace hair::detail {

//! One row per figure: the scope cells, the figure's name, its index (empty for a single
//! value) and its value (empty when it does not exist, NaN).
class FigureCsv
{
public:
    //! `header` without its newline, e.g. "scope,figure,index,value".
    explicit FigureCsv(const std::string& header) : text_(header + "\n") {}

    //! The cells before the figure's name in the rows that follow.
    void scope(const std::string& name) { prefix_ = name + ","; }
    void scope(const std::string& name, const std::string& wisp_id)
    {
        prefix_ = name + "," + wisp_id + ",";
    }

    void row(const std::string& figure, double v) { put(figure, "", format_csv_number(v)); }
    void row(const std::string& figure, std::uint64_t v) { row_int(figure, v); }
    void row(const std::string& figure, std::uint64_t index, double v)
    {
        put(figure, std::to_string(index), format_csv_number(v));
    }
    void row_int(const std::string& figure, std::uint64_t v) { put(figure, "", std::to_string(v)); }
    void row_int(const std::string& figure, std::uint64_t index, std::uint64_t v)
    {
        put(figure, std::to_string(index), std::to_string(v));
    }
    //! <figure>_count, _mean, _sd, _min, _max, `unit` after each but the count ("_cm":
    //! <figure>_mean_cm, ...; "" for a figure without a unit).
    void statistics(const std::string& figure, const SampleStatistics& s, const std::string& unit)
    {
        statistics_at(figure, "", s, unit);
    }
    void statistics(const std::string& figure, std::uint64_t index, const SampleStatistics& s,
                    const std::string& unit)
    {
        statistics_at(figure, std::to_string(index), s, unit);
    }

    std::string take() { return std::move(text_); }

private:
    void statistics_at(const std::string& figure, const std::string& index,
                       const SampleStatistics& s, const std::string& unit)
    {
        put(figure + "_count", index, std::to_string(s.count));
        put(figure + "_mean" + unit, index, format_csv_number(s.mean));
        put(figure + "_sd" + unit, index, format_csv_number(s.sd));
        put(figure + "_min" + unit, index, format_csv_number(s.min));
        put(figure + "_max" + unit, index, format_csv_number(s.max));
    }
    void put(const std::string& figure, const std::string& index, const std::string& value)
    {
        text_ += prefix_;
        text_ += figure;
        text_ += ',';
        text_ += index;
        text_ += ',';
        text_ += value;
        text_ += '\n';
    }

    std::string text_;
    std::string prefix_;
};

} // namespace hair::detail
