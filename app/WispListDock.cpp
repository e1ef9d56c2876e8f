#include "WispListDock.h"

#include <algorithm>
#include <cmath>

#include <QColorDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeyEvent>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "StyleSession.h"

namespace {

constexpr int IdRole = Qt::UserRole;

double linearToSrgb(double c)
{
    return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

double srgbToLinear(double c)
{
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

} // namespace

QColor WispListDock::toDisplayColour(const std::array<float, 3>& linear)
{
    return QColor::fromRgbF(linearToSrgb(linear[0]), linearToSrgb(linear[1]),
                            linearToSrgb(linear[2]));
}

std::array<float, 3> WispListDock::fromDisplayColour(const QColor& srgb)
{
    return {static_cast<float>(srgbToLinear(srgb.redF())),
            static_cast<float>(srgbToLinear(srgb.greenF())),
            static_cast<float>(srgbToLinear(srgb.blueF()))};
}

WispListDock::WispListDock(StyleSession* session, QWidget* parent)
    : QDockWidget(tr("Wisps"), parent), session_(session)
{
    setObjectName(QStringLiteral("WispListDock"));
    auto* body = new QWidget(this);
    auto* layout = new QVBoxLayout(body);
    table_ = new QTableWidget(0, ColumnCount, body);
    table_->setObjectName(QStringLiteral("wispTable"));
    table_->setHorizontalHeaderLabels(
        {tr("Name"), tr("Colour"), tr("Strands"), tr("Visible"), tr("Mirror Twin")});
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->setSelectionMode(QAbstractItemView::SingleSelection);
    table_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
    table_->verticalHeader()->hide();
    table_->horizontalHeader()->setSectionResizeMode(NameColumn, QHeaderView::Stretch);
    for (int c = ColourColumn; c < ColumnCount; ++c)
        table_->horizontalHeader()->setSectionResizeMode(c, QHeaderView::ResizeToContents);
    layout->addWidget(table_);

    auto* buttons = new QHBoxLayout;
    deleteButton_ = new QPushButton(tr("Delete"), body);
    deleteButton_->setObjectName(QStringLiteral("deleteButton"));
    deleteButton_->setToolTip(tr("Delete the selected wisp"));
    buttons->addStretch(1);
    buttons->addWidget(deleteButton_);
    layout->addLayout(buttons);
    setWidget(body);

    // The Delete key in the table is a key press, not a shortcut: in the main window Edit >
    // Delete Wisp holds the key for the whole window, and a second shortcut on the same key made
    // both ambiguous (Qt then runs neither). With the window's action enabled it deletes the
    // selected wisp (the one selected here); a dock on its own deletes through keyPress below.
    table_->installEventFilter(this);

    connect(deleteButton_, &QPushButton::clicked, this, &WispListDock::deleteSelected);
    connect(table_, &QTableWidget::itemSelectionChanged, this, &WispListDock::selectionChanged_);
    connect(table_, &QTableWidget::cellClicked, this, [this](int row, int column) {
        if (column == ColourColumn)
            if (QTableWidgetItem* item = table_->item(row, NameColumn))
                chooseColour(item->data(IdRole).toUInt());
    });
    connect(table_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
        if (updating_)
            return;
        const int row = item->row();
        const std::uint32_t id = table_->item(row, NameColumn)->data(IdRole).toUInt();
        if (item->column() == NameColumn)
        {
            const hair::Wisp* w = session_->wisp(id);
            if (w && item->text() != QString::fromStdString(w->name) &&
                !session_->renameWisp(id, item->text()))
                updateRow_(row, id); // refused: show the name in force
        }
        else if (item->column() == VisibleColumn)
            session_->setWispVisible(id, item->checkState() == Qt::Checked);
    });

    connect(session_, &StyleSession::documentReset, this, &WispListDock::rebuild_);
    connect(session_, &StyleSession::wispAdded, this, &WispListDock::insertRow_);
    connect(session_, &StyleSession::wispRemoved, this, [this](std::uint32_t id) {
        const int row = rowOf(id);
        if (row < 0)
            return;
        // Qt moves the selection to a neighbour when the current row goes, even when the view
        // already cleared the selection: keep what was selected (a second Delete must not delete
        // the neighbour).
        const std::optional<std::uint32_t> keep = selected_ == id ? std::nullopt : selected_;
        updating_ = true;
        table_->removeRow(row);
        table_->clearSelection();
        if (keep)
            if (const int kept = rowOf(*keep); kept >= 0)
                table_->selectRow(kept);
        updating_ = false;
        selectionChanged_();
    });
    const auto update = [this](std::uint32_t id) {
        const int row = rowOf(id);
        if (row >= 0)
            updateRow_(row, id);
    };
    connect(session_, &StyleSession::wispChanged, this, update);
    connect(session_, &StyleSession::strandsChanged, this, update);
    connect(session_, &StyleSession::wispVisibilityChanged, this,
            [update](std::uint32_t id, bool) { update(id); });
    connect(session_, &StyleSession::liveSymmetryChanged, this, [this](bool) {
        for (int row = 0; row < table_->rowCount(); ++row)
            updateRow_(row, table_->item(row, NameColumn)->data(IdRole).toUInt());
    });
    rebuild_();
}

std::optional<std::uint32_t> WispListDock::selectedWisp() const
{
    return selected_;
}

int WispListDock::rowOf(std::uint32_t id) const
{
    for (int row = 0; row < table_->rowCount(); ++row)
        if (const QTableWidgetItem* item = table_->item(row, NameColumn);
            item && item->data(IdRole).toUInt() == id)
            return row;
    return -1;
}

void WispListDock::selectWisp(std::uint32_t id)
{
    const int row = rowOf(id);
    if (row < 0)
        return;
    table_->selectRow(row); // itemSelectionChanged -> selectionChanged_
}

void WispListDock::clearSelection()
{
    table_->clearSelection();
}

bool WispListDock::eventFilter(QObject* watched, QEvent* event)
{
    if (watched == table_ && event->type() == QEvent::KeyPress &&
        static_cast<QKeyEvent*>(event)->matches(QKeySequence::Delete) && selected_)
    {
        deleteSelected();
        return true;
    }
    return QDockWidget::eventFilter(watched, event);
}

void WispListDock::deleteSelected()
{
    if (selected_)
        session_->deleteWisp(*selected_);
}

void WispListDock::chooseColour(std::uint32_t id)
{
    const hair::Wisp* w = session_->wisp(id);
    if (!w)
        return;
    const QColor chosen = QColorDialog::getColor(
        toDisplayColour(w->colour), this, tr("Colour of %1").arg(QString::fromStdString(w->name)));
    if (chosen.isValid())
        session_->setWispColour(id, fromDisplayColour(chosen));
}

void WispListDock::rebuild_()
{
    updating_ = true;
    table_->setRowCount(0);
    updating_ = false;
    if (session_->hasHead())
        for (const hair::Wisp& w : session_->document().wisps)
            insertRow_(w.id);
    selectionChanged_();
}

void WispListDock::insertRow_(std::uint32_t id)
{
    // The table mirrors the document's order: the row is the wisp's index there (an undone
    // delete comes back in place).
    const auto& wisps = session_->document().wisps;
    int row = 0;
    while (row < static_cast<int>(wisps.size()) && wisps[static_cast<std::size_t>(row)].id != id)
        ++row;
    row = std::min(row, table_->rowCount());
    updating_ = true;
    table_->insertRow(row);
    auto* name = new QTableWidgetItem;
    name->setData(IdRole, id);
    table_->setItem(row, NameColumn, name);
    auto* colour = new QTableWidgetItem;
    colour->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    colour->setToolTip(tr("Click to change the colour"));
    table_->setItem(row, ColourColumn, colour);
    auto* strands = new QTableWidgetItem;
    strands->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    strands->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    table_->setItem(row, StrandsColumn, strands);
    auto* visible = new QTableWidgetItem;
    visible->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsUserCheckable);
    table_->setItem(row, VisibleColumn, visible);
    auto* twin = new QTableWidgetItem;
    twin->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    table_->setItem(row, TwinColumn, twin);
    updating_ = false;
    updateRow_(row, id);
}

void WispListDock::updateRow_(int row, std::uint32_t id)
{
    const hair::Wisp* w = session_->wisp(id);
    if (!w)
        return;
    updating_ = true;
    table_->item(row, NameColumn)->setText(QString::fromStdString(w->name));
    table_->item(row, ColourColumn)->setBackground(toDisplayColour(w->colour));
    table_->item(row, StrandsColumn)
        ->setText(QString::number(session_->strands(id).strand_count()));
    table_->item(row, VisibleColumn)
        ->setCheckState(session_->isWispVisible(id) ? Qt::Checked : Qt::Unchecked);
    QTableWidgetItem* twin = table_->item(row, TwinColumn);
    twin->setText(w->mirror_of ? tr("linked to %1").arg(*w->mirror_of) : QString());
    twin->setToolTip(w->mirror_of ? (session_->liveSymmetry()
                                         ? tr("Edits of this wisp or of wisp %1 change both "
                                              "(Edit > Live Symmetry is on)")
                                         : tr("Linked to wisp %1; Edit > Live Symmetry is off, so "
                                              "edits are not followed"))
                                        .arg(*w->mirror_of)
                                  : QString());
    updating_ = false;
}

void WispListDock::selectionChanged_()
{
    if (updating_)
        return; // the table is being rebuilt or a row removed: the caller reports once it is done
    std::optional<std::uint32_t> now;
    const QList<QTableWidgetItem*> items = table_->selectedItems();
    for (const QTableWidgetItem* item : items)
        if (item->column() == NameColumn)
            now = item->data(IdRole).toUInt();
    deleteButton_->setEnabled(now.has_value());
    if (now == selected_)
        return;
    selected_ = now;
    if (selected_)
        emit wispSelected(*selected_);
    else
        emit selectionCleared();
}
