// Legends that cover no data (issue 20): the legend of a plot is put in the inset corner of its
// axis rect under which the fewest plotted points and line segments lie; where every corner
// covers some, the value axis is extended upwards by the legend's height so that the top corners
// are free. Placement works in pixels at the size the plot will be drawn at (a report's plot is
// drawn at its page size, not its widget size), so it is done after the data and axes are set.
#pragma once

#include <QSize>

namespace probecal::ui {

class PlotView;

// Set on a plot by PlaceLegendClear: its legend is placed again when the plot is resized.
inline constexpr const char* kPlaceLegendProperty = "probecal_place_legend";

// Places the visible legend of `plot` as above, laid out at `size` (invalid: the widget's size).
void PlaceLegendClear(PlotView* plot, QSize size = {});
// How many plotted points and segment midpoints lie under the legend as laid out at `size`
// (0 for a hidden legend): what PlaceLegendClear makes 0, for the tests.
int PointsUnderLegend(PlotView* plot, QSize size = {});

}  // namespace probecal::ui
