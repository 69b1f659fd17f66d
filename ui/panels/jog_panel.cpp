// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/jog_panel.hpp"

#include <QApplication>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QSpacerItem>
#include <QTimer>
#include <cmath>

#include "connection/rt_connection.hpp"
#include "link/link_names.hpp"
#include "panels/value_field.hpp"
#include "widgets/message_line.hpp"

namespace nacelle::ui {

JogPanel::JogPanel(RtConnection& rt, const JogAxes& axes, QWidget* parent)
    : QWidget(parent), rt_(rt), axes_(axes) {
  const char* const* names = axes_.names;
  auto* layout = new QGridLayout(this);
  speed_ = new QSlider(Qt::Horizontal, this);
  speed_->setRange(1, 100);
  speed_->setValue(25);
  speed_->setToolTip(axes_.speed_tip);
  speed_value_ = new QLabel(this);
  speed_value_->setObjectName("jogSpeedValue");
  speed_value_->setMinimumWidth(speed_value_->fontMetrics().horizontalAdvance("100 %") + 4);
  const auto show_speed = [this] { speed_value_->setText(QString("%1 %").arg(speed_->value())); };
  connect(speed_, &QSlider::valueChanged, this, show_speed);
  show_speed();
  layout->addWidget(new QLabel("speed", this), 0, 0);
  layout->addWidget(speed_, 0, 1, 1, 3);
  layout->addWidget(speed_value_, 0, 4);
  // Column heads instead of words on every button: the panel fits the 270-px column of a
  // 1366-pixel screen (with "step −" on its buttons the step column was off to the right).
  auto* hold_head = new QLabel("hold to jog", this);
  auto* step_head = new QLabel("step", this);
  for (QLabel* head : {hold_head, step_head}) {
    head->setAlignment(Qt::AlignCenter);
    head->setEnabled(false);  // drawn dim: a heading, not a value
  }
  layout->addWidget(hold_head, 1, 1, 1, 2);
  layout->addWidget(step_head, 1, 3, 1, 2);
  // A note on the drive jogs (ARCHI's move the nacelle): said once, above them.
  const bool drives_note = axes_.drives_note[0] != '\0';
  if (drives_note) {
    auto* drives_head = new QLabel(axes_.drives_note, this);
    drives_head->setWordWrap(true);
    drives_head->setEnabled(false);
    layout->addWidget(drives_head, 5, 0, 1, 5);
  }
  const auto row_of = [drives_note](int axis) {
    return axis + 2 + (drives_note && axis >= 3 ? 1 : 0);
  };
  for (int axis = 0; axis < 7; ++axis) {
    if (names[axis][0] == '\0') continue;  // no such axis on this robot
    const bool tip = axes_.tips[axis][0] != '\0';
    auto* label = new QLabel(names[axis], this);
    if (tip) label->setToolTip(QString(axes_.tips[axis]).arg(axis - 2));
    layout->addWidget(label, row_of(axis), 0);
    for (int d = 0; d < 2; ++d) {
      auto* b = new QPushButton(d == 0 ? "−" : "+", this);
      b->setAutoRepeat(false);
      b->setToolTip(tip ? QString("Hold to jog: %1; release to stop")
                              .arg(QString(axes_.tips[axis]).arg(axis - 2))
                        : QString("Hold to jog %1 %2; release to stop")
                              .arg(names[axis], d == 0 ? "down" : "up"));
      const int direction = d == 0 ? -1 : 1;
      connect(b, &QPushButton::pressed, this,
              [this, axis, direction] { startJog(axis, direction, Hold::kMouse); });
      // Qt lets the button up, with released(), also when the pointer leaves it still
      // pressed: the jog stops then too, and says why.
      connect(b, &QPushButton::released, this, [this] {
        const bool left_the_button = jogging() && hold_ == Hold::kMouse &&
                                     (QGuiApplication::mouseButtons() & Qt::LeftButton) != 0;
        stopJog();
        if (left_the_button) showPointerLeft();
      });
      // The style's 80-px minimum per text button would push the step column off the panel.
      b->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
      layout->addWidget(b, row_of(axis), 1 + d);
      buttons_[axis][d] = b;
    }
    if (axis < axes_.stepped_axes) {
      for (int d = 0; d < 2; ++d) {
        const int direction = d == 0 ? -1 : 1;
        auto* s = new QPushButton(d == 0 ? "−" : "+", this);
        s->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
        s->setObjectName(QString("step%1%2").arg(d == 0 ? "Minus" : "Plus").arg(axis));
        s->setToolTip(
            QString("Move %1 by the step size, %2").arg(names[axis], d == 0 ? "down" : "up"));
        connect(s, &QPushButton::clicked, this, [this, axis, direction] { step(axis, direction); });
        layout->addWidget(s, row_of(axis), 3 + d);
      }
    }
  }
  step_size_ = new ValueField("step", axes_.step_unit, 0.0001, 0.1, 4, this);
  step_size_->setSingleStep(0.001);
  step_size_->setValue(0.005);
  step_size_->setToolTip("Incremental step size");
  auto* step_size_label = new QLabel("step size", this);
  layout->addWidget(step_size_label, 10, 0);
  layout->addWidget(step_size_, 10, 1, 1, 4);
  // A robot that takes no jog steps shows none of their parts.
  for (QWidget* w : {static_cast<QWidget*>(step_head), static_cast<QWidget*>(step_size_label),
                     static_cast<QWidget*>(step_size_)})
    w->setVisible(axes_.stepped_axes > 0);
  // The reason sits under the steps, in two lines reserved for it: the buttons above never
  // move when it comes or goes (a scrolled panel's rows shifted under a held press once).
  reason_ = new MessageLine(2, this);
  reason_->setObjectName("jogReason");
  reason_->setColour(QColor("#ffa726"));
  layout->addWidget(reason_, 11, 0, 1, 5);
  // The spare height below everything: given to a row (the step size's can't grow), it went
  // to the rows of labels instead and opened holes between the speed, the heads and x.
  layout->addItem(new QSpacerItem(0, 0, QSizePolicy::Minimum, QSizePolicy::Expanding), 12, 0, 1, 5);
  layout->setRowStretch(12, 1);

  connect(&rt_, &RtConnection::statusUpdated, this, &JogPanel::onStatus);
  refresh_ = new QTimer(this);
  refresh_->setInterval(50);  // well inside nacelle-rt's 200 ms dead-man
  connect(refresh_, &QTimer::timeout, this, &JogPanel::refresh);
  // A jog never survives the window losing focus: a lost key release must not run the robot.
  connect(qApp, &QApplication::focusChanged, this, [this](QWidget*, QWidget* now) {
    if (now == nullptr) stopJog();
  });
  connect(qApp, &QApplication::applicationStateChanged, this, [this](Qt::ApplicationState state) {
    if (state != Qt::ApplicationActive) stopJog();
  });
}

void JogPanel::setTopSpeed(int axis, double speed) {
  if (axis >= 0 && axis < link::kJogAxisCount && std::isfinite(speed) && speed > 0.0)
    axes_.max_speed[axis] = speed;
}

QPushButton* JogPanel::button(int axis, int direction) const {
  return buttons_[axis][direction > 0 ? 1 : 0];
}

double JogPanel::speed(int axis) const {
  return axes_.max_speed[axis] * speed_->value() / 100.0;
}

void JogPanel::startJog(int axis, int direction, Hold hold) {
  if (axis_ >= 0) stopJog();  // one jog at a time: a second press ends the first
  axis_ = axis;
  direction_ = direction;
  hold_ = hold;
  jog_started_ = false;
  reason_->clear();
  reason_state_ = -1;
  // Every release in the application is seen, wherever the pointer went (a panel that
  // reflowed under a held button took its release elsewhere once, and the jog ran on).
  qApp->installEventFilter(this);
  refresh();
  if (axis_ >= 0) refresh_->start();
}

bool JogPanel::stillHeld() const {
  // The window system's word, not ours: the left button is down and it is still pressing
  // the button that started the jog.
  if (hold_ != Hold::kMouse) return true;  // the key jog ends on the key's release
  const QPushButton* b = buttons_[axis_][direction_ > 0 ? 1 : 0];
  return (QGuiApplication::mouseButtons() & Qt::LeftButton) && b != nullptr && b->isDown();
}

bool JogPanel::eventFilter(QObject* watched, QEvent* event) {
  if (axis_ >= 0) {
    switch (event->type()) {
      case QEvent::MouseButtonRelease:
        // Any release ends the jog: its own button's (which the button may not report if it
        // moved away from the pointer), or any other, which means the press is over.
        stopJog();
        break;
      case QEvent::KeyRelease:
        // The key jog's own key ends it in the window; its auto-repeat continues it. Any
        // other key's release ends a jog: a jog runs only while nothing else happens.
        if (!static_cast<QKeyEvent*>(event)->isAutoRepeat() && hold_ == Hold::kMouse) stopJog();
        break;
      default:
        break;
    }
  }
  return QWidget::eventFilter(watched, event);
}

void JogPanel::hideEvent(QHideEvent* event) {
  stopJog();  // a panel out of sight (another tab, closed) runs nothing
  QWidget::hideEvent(event);
}

void JogPanel::refresh() {
  if (axis_ < 0) return;
  if (jog_started_ && !stillHeld()) {
    // Still pressed, but no longer on the button: Qt lets the button up when the pointer
    // leaves it. The jog stops, as on a release; the operator is told why.
    const bool left_the_button =
        hold_ == Hold::kMouse && (QGuiApplication::mouseButtons() & Qt::LeftButton) != 0;
    stopJog();
    if (left_the_button) showPointerLeft();
    return;
  }
  link::Command c{};
  c.type = link::CommandType::kJog;
  c.axis = axis_;
  c.velocity = direction_ * speed(axis_);
  // Only the press starts a jog; a refresh after a dead-man stop must not start it again.
  c.flags = jog_started_ ? link::kJogContinue : 0;
  jog_started_ = true;
  const bool press = (c.flags & link::kJogContinue) == 0;
  // The reply comes while the refreshes go on; one for a jog ended here since is not this jog's.
  const std::uint64_t jog = jog_serial_;
  rt_.send(
      c, this,
      [this, press, jog](const link::Reply& r) {
        if (jog != jog_serial_ || axis_ < 0) return;
        if (r.status != link::ReplyStatus::kAccepted) {
          // A refresh the RT refused because the jog had ended says so itself ("jog ended:
          // …"); anything else is a refusal.
          const QString text = QString::fromUtf8(r.text);
          showReason(r.reason == link::RejectReason::kJogEnded
                         ? text
                         : QString("jog refused: %1").arg(text),
                     r.reason);
          refresh_->stop();
          axis_ = -1;
          ++jog_serial_;
          qApp->removeEventFilter(this);
        } else if (press && r.text[0] != '\0') {
          showReason(QString::fromUtf8(r.text), link::RejectReason::kNone);  // e.g. speed clamped
        }
      },
      200);
}

void JogPanel::showPointerLeft() {
  showReason("jog stopped: the pointer left the button (press and hold it again)",
             link::RejectReason::kNone);
}

void JogPanel::showReason(const QString& text, link::RejectReason reason) {
  reason_->setText(text);
  // Refused for the state the machine was in: true only while it stays in it. Limits and
  // bad values stay until the next press.
  reason_state_ =
      reason == link::RejectReason::kBadState ? static_cast<int>(rt_.status().state) : -1;
}

void JogPanel::onStatus() {
  if (reason_state_ >= 0 && static_cast<int>(rt_.status().state) != reason_state_) {
    reason_->clear();
    reason_state_ = -1;
  }
}

QString JogPanel::reason() const {
  return reason_->text();
}

QWidget* JogPanel::takeReasonLine() {
  layout()->removeWidget(reason_);
  reason_->setContentsMargins(layout()->contentsMargins().left(), 0,
                              layout()->contentsMargins().right(), 2);
  return reason_;
}

void JogPanel::stopJog() {
  if (axis_ < 0) return;
  qApp->removeEventFilter(this);
  refresh_->stop();
  link::Command c{};
  c.type = link::CommandType::kJog;
  c.axis = axis_;
  c.velocity = 0.0;
  c.flags = link::kJogContinue;
  axis_ = -1;
  ++jog_serial_;
  rt_.send(c);  // ramps down; the dead-man would stop it anyway
}

void JogPanel::step(int axis, int direction) {
  if (!step_size_->acceptable()) {
    reason_->setText(QString("step refused: %1").arg(step_size_->problem()));
    return;
  }
  link::Command c{};
  c.type = link::CommandType::kJogStep;
  c.axis = axis;
  c.step = direction * step_size_->value();
  c.velocity = speed(axis);
  rt_.send(c, this, [this](const link::Reply& r) {
    if (r.status == link::ReplyStatus::kAccepted)
      reason_->clear();
    else
      showReason(QString("step refused: %1").arg(r.text), r.reason);
  });
}

}  // namespace nacelle::ui
