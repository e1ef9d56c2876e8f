#include "StatisticsChart.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <QFileInfo>
#include <QImageWriter>
#include <QTimer>
#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkAxis.h>
#include <vtkContext2D.h>
#include <vtkContextItem.h>
#include <vtkObjectFactory.h>
#include <vtkPlot.h>
#include <vtkRect.h>
#include <vtkTable.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTextProperty.h>

//! A scene item painted after the chart that keeps the legend's box as the chart laid it out: the
//! box needs a painter to measure the labels (vtkChartLegend::GetBoundingRect), which there is
//! only while the scene paints.
class StatisticsChart::LegendProbe : public vtkContextItem
{
public:
    static LegendProbe* New();
    vtkTypeMacro(LegendProbe, vtkContextItem)

        bool Paint(vtkContext2D* painter) override
    {
        painted = legend && legend->GetVisible();
        if (painted)
            rect = legend->GetBoundingRect(painter);
        return true;
    }

    vtkChartLegend* legend{nullptr};
    vtkRectf rect;
    bool painted{false};
};
vtkStandardNewMacro(StatisticsChart::LegendProbe);

StatisticsChart::StatisticsChart(QWidget* parent)
    : QWidget(parent), vtkWidget_(new QVTKOpenGLNativeWidget(this))
{
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(vtkWidget_);

    window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
    vtkWidget_->setRenderWindow(window_);
    view_ = vtkSmartPointer<vtkContextView>::New();
    view_->SetRenderWindow(window_);
    view_->SetInteractor(window_->GetInteractor());
    view_->GetRenderer()->SetBackground(1.0, 1.0, 1.0);

    chart_ = vtkSmartPointer<vtkChartXY>::New();
    chart_->SetShowLegend(true);
    chart_->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    chart_->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
    chart_->GetLegend()->GetLabelProperties()->SetFontSize(11);
    for (int a : {vtkAxis::BOTTOM, vtkAxis::LEFT})
    {
        chart_->GetAxis(a)->GetTitleProperties()->SetFontSize(12);
        chart_->GetAxis(a)->GetTitleProperties()->BoldOff();
        chart_->GetAxis(a)->GetLabelProperties()->SetFontSize(11);
    }
    view_->GetScene()->AddItem(chart_);
    // After the chart: it reads where the legend was laid out (only a painter measures text).
    legendProbe_ = vtkSmartPointer<LegendProbe>::New();
    legendProbe_->legend = chart_->GetLegend();
    view_->GetScene()->AddItem(legendProbe_);
    // Small enough for two charts and the figures beside them in the Statistics dock between the
    // side docks of a 1280-pixel window.
    setMinimumSize(180, 150);
}

StatisticsChart::~StatisticsChart() = default;

vtkChartXY* StatisticsChart::chart() const
{
    return chart_;
}

vtkSmartPointer<vtkDoubleArray> StatisticsChart::addColumn(vtkTable* table, const char* name,
                                                           vtkIdType rows)
{
    auto a = vtkSmartPointer<vtkDoubleArray>::New();
    a->SetName(name);
    a->SetNumberOfValues(rows);
    table->AddColumn(a);
    return a;
}

void StatisticsChart::setAxisTitles(const QString& bottom, const QString& left)
{
    chart_->GetAxis(vtkAxis::BOTTOM)->SetTitle(bottom.toStdString());
    chart_->GetAxis(vtkAxis::LEFT)->SetTitle(left.toStdString());
}

void StatisticsChart::setLegendCorner(Qt::Corner corner)
{
    vtkChartLegend* legend = chart_->GetLegend();
    const bool left = corner == Qt::TopLeftCorner || corner == Qt::BottomLeftCorner;
    const bool top = corner == Qt::TopLeftCorner || corner == Qt::TopRightCorner;
    legend->SetHorizontalAlignment(left ? vtkChartLegend::LEFT : vtkChartLegend::RIGHT);
    legend->SetVerticalAlignment(top ? vtkChartLegend::TOP : vtkChartLegend::BOTTOM);
}

void StatisticsChart::setBottomRange(double lo, double hi)
{
    vtkAxis* x = chart_->GetAxis(vtkAxis::BOTTOM);
    if (lo < hi)
    {
        x->SetBehavior(vtkAxis::FIXED);
        x->SetRange(lo, hi);
    }
    else
        x->SetBehavior(vtkAxis::AUTO);
}

QRectF StatisticsChart::plotRect() const
{
    const int* a = chart_->GetPoint1();
    const int* b = chart_->GetPoint2();
    return QRectF(a[0], a[1], b[0] - a[0], b[1] - a[1]).normalized();
}

QRectF StatisticsChart::legendRect() const
{
    if (!chart_->GetShowLegend() || !legendProbe_->painted)
        return {};
    const vtkRectf& r = legendProbe_->rect;
    return QRectF(r.GetX(), r.GetY(), r.GetWidth(), r.GetHeight());
}

bool StatisticsChart::keepLegendClear_()
{
    vtkAxis* left = chart_->GetAxis(vtkAxis::LEFT);
    const double before[3]{static_cast<double>(left->GetBehavior()), left->GetMinimum(),
                           left->GetMaximum()};
    const auto changed = [&] {
        return left->GetBehavior() != static_cast<int>(before[0]) ||
               std::abs(left->GetMinimum() - before[1]) > 1e-9 * std::abs(before[1]) ||
               std::abs(left->GetMaximum() - before[2]) > 1e-3 * std::abs(before[2]);
    };
    const bool top = chart_->GetLegend()->GetVerticalAlignment() == vtkChartLegend::TOP;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    int shown = 0;
    for (vtkIdType i = 0; i < chart_->GetNumberOfPlots(); ++i)
    {
        vtkPlot* plot = chart_->GetPlot(i);
        if (!plot->GetVisible() || !plot->GetInput() || plot->GetInput()->GetNumberOfRows() == 0)
            continue;
        double bounds[4]{};
        plot->GetBounds(bounds);
        if (!(bounds[2] <= bounds[3]) || !std::isfinite(bounds[2]) || !std::isfinite(bounds[3]))
            continue;
        lo = std::min(lo, bounds[2]);
        hi = std::max(hi, bounds[3]);
        ++shown;
    }
    // The legend's height and the plot area's, in scene pixels: as last laid out, else estimated
    // from the fonts (one row of 11-point text and padding per labelled plot) and the widget.
    const double scale = vtkWidget_->devicePixelRatioF();
    QRectF plot = plotRect();
    if (plot.height() < 40.0)
        plot = QRectF(0.0, 0.0, vtkWidget_->width() * scale, (vtkWidget_->height() - 70) * scale);
    if (!top || !chart_->GetShowLegend() || shown == 0 || plot.height() < 40.0)
    {
        left->SetBehavior(vtkAxis::AUTO);
        return changed();
    }
    const double bottom = std::min(0.0, lo);
    if (!(hi > bottom))
        hi = bottom + 1.0;
    QRectF legend = legendRect();
    if (legend.height() <= 0.0)
        legend = QRectF(0.0, 0.0, 0.0, (17.0 * shown + 10.0) * scale);
    // The legend hangs a few pixels below the top of the plot area; a margin under it.
    const double fraction = std::clamp((legend.height() + 12.0 * scale) / plot.height(), 0.0, 0.6);
    left->SetBehavior(vtkAxis::FIXED);
    left->SetRange(bottom, bottom + (hi - bottom) / (1.0 - fraction));
    return changed();
}

void StatisticsChart::render()
{
    chart_->Update();
    keepLegendClear_();
    // Before the widget is shown there is no context; its first paint renders anyway.
    if (!vtkWidget_->isVisible())
        return;
    window_->Render();
    // Again with the legend's and the plot area's size of this layout, when they moved the axis.
    if (keepLegendClear_())
        window_->Render();
}

void StatisticsChart::resizeEvent(QResizeEvent* event)
{
    QWidget::resizeEvent(event);
    // The legend's room is a fraction of the plot's height: fit the axis to the new size.
    QTimer::singleShot(0, this, [this] { render(); });
}

void StatisticsChart::showEvent(QShowEvent* event)
{
    QWidget::showEvent(event);
    QTimer::singleShot(0, this, [this] { render(); });
}

QImage StatisticsChart::grabImage()
{
    render();
    return vtkWidget_->grabFramebuffer();
}

QString StatisticsChart::savePng(const QString& path)
{
    if (!vtkWidget_->isVisible())
        return tr("The chart is not on screen: show the Statistics dock first.");
    const QImage image = grabImage();
    if (image.isNull())
        return tr("The chart could not be drawn.");
    QImageWriter writer(path, "png");
    if (!writer.write(image))
        return tr("Could not write %1: %2").arg(path, writer.errorString());
    return {};
}
