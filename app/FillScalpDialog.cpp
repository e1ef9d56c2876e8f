#include "FillScalpDialog.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QPolygonF>
#include <QRadioButton>
#include <QSpinBox>
#include <QStandardItemModel>
#include <QTimer>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include "hair/base/errors.h"

#include <glm/geometric.hpp>

#include "hair/geometry/catmull_rom.h"

namespace {

constexpr int kPreviewWidth = 420;
constexpr int kPreviewHeight = 360;

} // namespace

namespace {
constexpr int kDrawnParting = -1; //!< the parting combo's data for "along the selection"
} // namespace

FillScalpDialog::FillScalpDialog(std::shared_ptr<const hair::Head> head, hair::StyleDocument doc,
                                 QWidget* parent, std::vector<std::uint32_t> selection)
    : QDialog(parent), head_(std::move(head)), doc_(std::move(doc))
{
    setObjectName(QStringLiteral("fillScalpDialog"));
    setWindowTitle(tr("Fill Scalp"));

    auto* form = new QFormLayout;
    count_ = new QSpinBox(this);
    count_->setObjectName(QStringLiteral("fillWispCount"));
    count_->setRange(1, 100000);
    count_->setValue(400);
    count_->setKeyboardTracking(false);
    count_->setToolTip(tr("How many wisps the scalp is divided into (near-equal areas)"));
    form->addRow(tr("&Wisps:"), count_);

    length_ = new QDoubleSpinBox(this);
    length_->setObjectName(QStringLiteral("fillLength"));
    length_->setRange(0.1, 1000.0);
    length_->setDecimals(1);
    length_->setSuffix(tr(" cm"));
    length_->setValue(doc_.defaults.new_wisp_length > 0.0 ? doc_.defaults.new_wisp_length : 10.0);
    length_->setKeyboardTracking(false);
    length_->setToolTip(tr("Length of every key strand"));
    form->addRow(tr("&Length:"), length_);

    parting_ = new QComboBox(this);
    parting_->setObjectName(QStringLiteral("fillParting"));
    parting_->addItem(tr("Centre"), static_cast<int>(hair::PartingPreset::Centre));
    parting_->addItem(tr("Left side"), static_cast<int>(hair::PartingPreset::Left));
    parting_->addItem(tr("Right side"), static_cast<int>(hair::PartingPreset::Right));
    parting_->addItem(tr("None"), static_cast<int>(hair::PartingPreset::None));
    parting_->addItem(tr("Along the selected triangles"), kDrawnParting);
    if (selection.empty())
        drawnError_ = tr("Select a strip of scalp triangles along the parting first (Select "
                         "Triangles, Alt-drag paints with the brush).");
    else
        try
        {
            drawnLine_ = hair::parting_line_from_triangles(*head_, selection);
        }
        catch (const hair::HairError& e)
        {
            drawnError_ = QString::fromStdString(e.what());
        }
    if (auto* model = qobject_cast<QStandardItemModel*>(parting_->model()))
        if (QStandardItem* item = model->item(parting_->count() - 1))
        {
            item->setEnabled(drawnError_.isEmpty());
            item->setToolTip(drawnError_.isEmpty()
                                 ? tr("The hair parts along the %1 selected triangles, followed "
                                      "in order along the strip's length")
                                       .arg(selection.size())
                                 : drawnError_);
        }
    parting_->setToolTip(tr("Where the hair parts; it flows away from the parting on both sides "
                            "(left and right are the subject's)"));
    form->addRow(tr("&Parting:"), parting_);

    flow_ = new QComboBox(this);
    flow_->setObjectName(QStringLiteral("fillFlow"));
    flow_->addItem(tr("Back"), QStringLiteral("back"));
    flow_->addItem(tr("Forward"), QStringLiteral("forward"));
    flow_->addItem(tr("Down"), QStringLiteral("down"));
    flow_->setToolTip(tr("The overall direction the hair is combed in, besides gravity"));
    form->addRow(tr("&Flow:"), flow_);

    seed_ = new QSpinBox(this);
    seed_->setObjectName(QStringLiteral("fillSeed"));
    seed_->setRange(0, std::numeric_limits<int>::max());
    seed_->setValue(1);
    seed_->setKeyboardTracking(false);
    seed_->setToolTip(tr("Another seed divides the scalp differently"));
    form->addRow(tr("&Seed:"), seed_);

    replace_ = new QRadioButton(tr("&Replace all wisps"), this);
    replace_->setObjectName(QStringLiteral("fillReplaceAll"));
    free_ = new QRadioButton(tr("Fill only the scalp &no wisp covers"), this);
    free_->setObjectName(QStringLiteral("fillFreeScalp"));
    replace_->setChecked(true);
    auto* modes = new QVBoxLayout;
    modes->addWidget(replace_);
    modes->addWidget(free_);
    form->addRow(tr("Wisps:"), modes);

    preview_ = new QLabel(this);
    preview_->setObjectName(QStringLiteral("fillPreview"));
    preview_->setFixedSize(kPreviewWidth, kPreviewHeight);
    preview_->setAlignment(Qt::AlignCenter);
    status_ = new QLabel(this);
    status_->setObjectName(QStringLiteral("fillStatus"));
    status_->setWordWrap(true);

    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);

    auto* left = new QVBoxLayout;
    left->addLayout(form);
    left->addStretch(1);
    auto* right = new QVBoxLayout;
    right->addWidget(preview_);
    right->addWidget(status_);
    auto* top = new QHBoxLayout;
    top->addLayout(left);
    top->addLayout(right);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(top);
    layout->addWidget(buttons);

    debounce_ = new QTimer(this);
    debounce_->setSingleShot(true);
    debounce_->setInterval(300);
    connect(debounce_, &QTimer::timeout, this, &FillScalpDialog::start_);
    connect(&watcher_, &QFutureWatcher<Result>::finished, this, &FillScalpDialog::finished_);

    connect(count_, qOverload<int>(&QSpinBox::valueChanged), this, &FillScalpDialog::changed_);
    connect(length_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            &FillScalpDialog::changed_);
    connect(parting_, qOverload<int>(&QComboBox::currentIndexChanged), this,
            &FillScalpDialog::changed_);
    connect(flow_, qOverload<int>(&QComboBox::currentIndexChanged), this,
            &FillScalpDialog::changed_);
    connect(seed_, qOverload<int>(&QSpinBox::valueChanged), this, &FillScalpDialog::changed_);
    connect(replace_, &QRadioButton::toggled, this, &FillScalpDialog::changed_);

    image_ = QImage(kPreviewWidth, kPreviewHeight, QImage::Format_RGB32);
    image_.fill(Qt::white);
    preview_->setPixmap(QPixmap::fromImage(image_));
    changed_();
}

FillScalpDialog::~FillScalpDialog()
{
    // The computation holds copies of what it needs; wait for it so that it never outlives us.
    watcher_.waitForFinished();
}

hair::FillOptions FillScalpDialog::options() const
{
    hair::FillOptions o;
    o.wisps = count_->value();
    o.length_cm = length_->value();
    const int parting = parting_->currentData().toInt();
    if (parting == kDrawnParting)
    {
        o.parting = hair::PartingPreset::None;
        o.parting_line = drawnLine_;
    }
    else
        o.parting = static_cast<hair::PartingPreset>(parting);
    o.flow = hair::parse_flow(flow_->currentData().toString().toStdString());
    o.seed = static_cast<std::uint64_t>(seed_->value());
    return o;
}

bool FillScalpDialog::replaceAll() const
{
    return replace_->isChecked();
}

void FillScalpDialog::setWispCount(int count)
{
    count_->setValue(count);
}

void FillScalpDialog::setLengthCm(double cm)
{
    length_->setValue(cm);
}

void FillScalpDialog::setParting(hair::PartingPreset parting)
{
    parting_->setCurrentIndex(parting_->findData(static_cast<int>(parting)));
}

bool FillScalpDialog::setDrawnParting()
{
    if (drawnLine_.empty())
        return false;
    parting_->setCurrentIndex(parting_->findData(kDrawnParting));
    return true;
}

void FillScalpDialog::setFlow(const QString& flow)
{
    flow_->setCurrentIndex(flow_->findData(flow));
}

void FillScalpDialog::setReplaceAll(bool replace)
{
    (replace ? replace_ : free_)->setChecked(true);
}

bool FillScalpDialog::isPreviewCurrent() const
{
    return !debounce_->isActive() && running_ < 0 && shown_.serial == serial_;
}

std::vector<hair::Wisp> FillScalpDialog::wisps()
{
    if (!isPreviewCurrent())
    {
        debounce_->stop();
        watcher_.waitForFinished();
        running_ = -1;
        shown_ = compute_(head_, doc_, options(), replaceAll(), serial_);
        error_ = shown_.error;
        render_();
    }
    return shown_.wisps;
}

FillScalpDialog::Result FillScalpDialog::compute_(std::shared_ptr<const hair::Head> head,
                                                  hair::StyleDocument doc,
                                                  hair::FillOptions options, bool replaceAll,
                                                  int serial)
{
    Result r;
    r.serial = serial;
    try
    {
        r.wisps =
            hair::fill_wisps(doc, *head, options,
                             replaceAll ? hair::FillMode::ReplaceAll : hair::FillMode::FreeScalp);
    }
    catch (const std::exception& e)
    {
        r.wisps.clear();
        r.error = QString::fromStdString(e.what());
    }
    return r;
}

void FillScalpDialog::changed_()
{
    ++serial_;
    status_->setText(tr("Computing the preview..."));
    debounce_->start();
}

void FillScalpDialog::start_()
{
    if (running_ >= 0)
        return; // finished_ starts the next one
    running_ = serial_;
    watcher_.setFuture(QtConcurrent::run(&FillScalpDialog::compute_, head_, doc_, options(),
                                         replaceAll(), serial_));
}

void FillScalpDialog::finished_()
{
    if (running_ < 0)
        return; // wisps() took over and computed it in place
    running_ = -1;
    shown_ = watcher_.result();
    error_ = shown_.error;
    render_();
    if (shown_.serial != serial_ && !debounce_->isActive())
        start_();
}

void FillScalpDialog::render_()
{
    ++previews_;
    const hair::Head& head = *head_;
    const hair::TriangleMesh& mesh = head.mesh();
    // A three-quarter view from the front, the subject's left (+X) and above.
    const glm::dvec3 toCamera = glm::normalize(glm::dvec3(0.75, 0.35, 0.8));
    const glm::dvec3 right = glm::normalize(glm::cross(glm::dvec3(0.0, 1.0, 0.0), toCamera));
    const glm::dvec3 up = glm::cross(toCamera, right);

    // Which wisp each triangle is in, and every wisp that stays.
    std::vector<const hair::Wisp*> owner(mesh.triangle_count(), nullptr);
    std::vector<const hair::Wisp*> drawn;
    if (!replaceAll())
        for (const hair::Wisp& w : doc_.wisps)
            drawn.push_back(&w);
    for (const hair::Wisp& w : shown_.wisps)
        drawn.push_back(&w);
    for (const hair::Wisp* w : drawn)
        for (std::uint32_t t : w->triangles)
            if (t < owner.size())
                owner[t] = w;

    struct Item
    {
        double depth;
        QPolygonF shape;
        QColor colour;
        bool line;
    };
    std::vector<Item> items;
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    const auto project = [&](const glm::dvec3& p) {
        return QPointF(glm::dot(p, right), -glm::dot(p, up));
    };
    for (const glm::dvec3& p : mesh.positions)
    {
        const QPointF q = project(p);
        xmin = std::min(xmin, q.x());
        xmax = std::max(xmax, q.x());
        ymin = std::min(ymin, q.y());
        ymax = std::max(ymax, q.y());
    }
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    {
        const glm::dvec3 n = hair::triangle_normal(mesh, t);
        const double facing = glm::dot(n, toCamera);
        if (facing <= 0.0)
            continue;
        const hair::Triangle& tri = mesh.triangles[t];
        QPolygonF poly;
        double depth = 0.0;
        for (std::uint32_t v : tri)
        {
            poly << project(mesh.positions[v]);
            depth += glm::dot(mesh.positions[v], toCamera) / 3.0;
        }
        const double shade = 0.35 + 0.65 * facing;
        QColor c;
        if (const hair::Wisp* w = owner[t])
            c = QColor::fromRgbF(std::clamp(w->colour[0] * shade, 0.0, 1.0),
                                 std::clamp(w->colour[1] * shade, 0.0, 1.0),
                                 std::clamp(w->colour[2] * shade, 0.0, 1.0));
        else
            c = QColor::fromRgbF(0.82 * shade, 0.80 * shade, 0.78 * shade);
        items.push_back({depth, poly, c, false});
    }
    for (const hair::Wisp* w : drawn)
    {
        std::vector<glm::dvec3> points;
        for (const hair::ControlPoint& c : w->control_points)
            points.push_back(c.position);
        if (points.size() < 2)
            continue;
        try
        {
            const hair::SampledCurve curve =
                hair::sample_curve(hair::CatmullRomSpline(points, w->params.parameterization), 4);
            for (std::size_t i = 0; i + 1 < curve.positions.size(); ++i)
            {
                const glm::dvec3 a = curve.positions[i], b = curve.positions[i + 1];
                QPolygonF seg;
                seg << project(a) << project(b);
                // Slightly nearer than the surface it lies on.
                const double depth = glm::dot(0.5 * (a + b), toCamera);
                items.push_back({depth, seg,
                                 QColor::fromRgbF(w->colour[0] * 0.45, w->colour[1] * 0.45,
                                                  w->colour[2] * 0.45),
                                 true});
            }
        }
        catch (const std::exception&)
        {
            // A degenerate key strand is not drawn; the fill never makes one.
        }
    }
    std::stable_sort(items.begin(), items.end(),
                     [](const Item& a, const Item& b) { return a.depth < b.depth; });

    image_ = QImage(kPreviewWidth, kPreviewHeight, QImage::Format_RGB32);
    image_.fill(QColor(250, 250, 250));
    QPainter painter(&image_);
    painter.setRenderHint(QPainter::Antialiasing, true);
    const double scale = 0.92 * std::min(kPreviewWidth / std::max(xmax - xmin, 1e-12),
                                         kPreviewHeight / std::max(ymax - ymin, 1e-12));
    painter.translate(kPreviewWidth / 2.0, kPreviewHeight / 2.0);
    painter.scale(scale, scale);
    painter.translate(-(xmin + xmax) / 2.0, -(ymin + ymax) / 2.0);
    for (const Item& item : items)
    {
        if (item.line)
        {
            painter.setPen(QPen(item.colour, 1.5 / scale));
            painter.drawLine(item.shape[0], item.shape[1]);
        }
        else
        {
            painter.setPen(QPen(item.colour, 0.5 / scale));
            painter.setBrush(item.colour);
            painter.drawPolygon(item.shape);
        }
    }
    painter.end();
    preview_->setPixmap(QPixmap::fromImage(image_));

    if (!shown_.error.isEmpty())
        status_->setText(tr("Cannot fill: %1").arg(shown_.error));
    else
    {
        double sum = 0.0, lo = 1e300, hi = 0.0;
        for (const hair::Wisp& w : shown_.wisps)
        {
            double a = 0.0;
            for (std::uint32_t t : w.triangles)
                a += head.triangle_areas()[t];
            sum += a;
            lo = std::min(lo, a);
            hi = std::max(hi, a);
        }
        const double mean =
            shown_.wisps.empty() ? 0.0 : sum / static_cast<double>(shown_.wisps.size());
        const double cm2 = sum * head.units().cm_per_unit * head.units().cm_per_unit;
        status_->setText(
            tr("%1 wisps over %2 cm\u00b2 of scalp; wisp areas %3 to %4 of their mean.")
                .arg(shown_.wisps.size())
                .arg(cm2, 0, 'f', 1)
                .arg(mean > 0.0 ? lo / mean : 0.0, 0, 'f', 2)
                .arg(mean > 0.0 ? hi / mean : 0.0, 0, 'f', 2) +
            (mean > 0.0 && (lo < 0.75 * mean || hi > 1.25 * mean)
                 ? tr(" The scalp's triangles are too coarse for %1 wisps of near-equal area: "
                      "`hairgen fill --refine-scalp auto` writes a head with a finer scalp.")
                       .arg(shown_.wisps.size())
                 : QString()));
    }
    emit previewChanged();
}
