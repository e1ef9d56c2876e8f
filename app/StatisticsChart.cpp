#include "StatisticsChart.h"

#include <QFileInfo>
#include <QImageWriter>
#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTextProperty.h>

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
    // Small enough for two charts and the figures beside them in the Statistics dock between the
    // side docks of a 1280-pixel window.
    setMinimumSize(180, 150);
}

StatisticsChart::~StatisticsChart() = default;

vtkChartXY* StatisticsChart::chart() const
{
    return chart_;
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

void StatisticsChart::render()
{
    chart_->Update();
    // Before the widget is shown there is no context; its first paint renders anyway.
    if (vtkWidget_->isVisible())
        window_->Render();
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
