#pragma once

#include <cstdint>

#include <QLineEdit>

//! A line edit for a 64-bit unsigned seed (QSpinBox stops at 2^31 - 1). Emits seedEdited when
//! the user commits a value (Enter or focus out) that differs from the one shown.
class SeedEdit : public QLineEdit
{
    Q_OBJECT

public:
    explicit SeedEdit(QWidget* parent = nullptr);

    std::uint64_t seed() const { return seed_; }
    //! Shows `seed` without emitting seedEdited.
    void setSeed(std::uint64_t seed);

signals:
    void seedEdited(std::uint64_t seed);

private:
    void commit_();

    std::uint64_t seed_{0};
};
