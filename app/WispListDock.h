#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include <QColor>
#include <QDockWidget>

class QPushButton;
class QTableWidget;
class StyleSession;

//! The style's wisps in document order: name (editable: renames the wisp), colour swatch (click:
//! choose a colour), strand count and a visibility check box (view state only). Selecting a row
//! emits wispSelected; Delete (button or key) deletes the selected wisp through the session (the
//! key is no shortcut of its own: in the main window Edit > Delete Wisp's Del takes it).
//! The table follows the session's signals. The table is named "wispTable", the button
//! "deleteButton".
class WispListDock : public QDockWidget
{
    Q_OBJECT

public:
    enum Column
    {
        NameColumn = 0,
        ColourColumn,
        StrandsColumn,
        VisibleColumn,
        TwinColumn, //!< live symmetry: "linked to N" for a wisp with a mirror twin
        ColumnCount
    };

    explicit WispListDock(StyleSession* session, QWidget* parent = nullptr);

    std::optional<std::uint32_t> selectedWisp() const;
    //! The row showing wisp `id`, or -1.
    int rowOf(std::uint32_t id) const;
    QTableWidget* table() const { return table_; }

    //! Wisp colours are linear RGB; swatches and the colour dialog are sRGB.
    static QColor toDisplayColour(const std::array<float, 3>& linear);
    static std::array<float, 3> fromDisplayColour(const QColor& srgb);

public slots:
    //! Selects wisp `id`'s row (emits wispSelected if the selection changes).
    void selectWisp(std::uint32_t id);
    void clearSelection();
    //! Deletes the selected wisp, if any.
    void deleteSelected();
    //! Asks for a new colour for wisp `id` (QColorDialog) and sets it.
    void chooseColour(std::uint32_t id);

signals:
    void wispSelected(std::uint32_t id);
    void selectionCleared();

protected:
    //! The Delete key in the table deletes the selected wisp (when no window shortcut takes it).
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void rebuild_();
    void insertRow_(std::uint32_t id);
    void updateRow_(int row, std::uint32_t id);
    void selectionChanged_();

    StyleSession* session_;
    QTableWidget* table_;
    QPushButton* deleteButton_;
    std::optional<std::uint32_t> selected_;
    bool updating_{false};
};
