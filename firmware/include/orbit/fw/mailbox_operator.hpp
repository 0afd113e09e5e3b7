// The RT side of the command channel: the newest command an input thread published, as the
// cycle's OperatorSource. Staleness is judged by the supervisor from the command's stamp; before
// the first command the operator counts as not engaged.
#pragma once

#include "orbit/fw/mailbox.hpp"
#include "orbit/fw/operator_input.hpp"

namespace orbit::fw {

using CommandMailbox = Mailbox<OperatorInput>;

class MailboxOperator final : public OperatorSource {
 public:
  explicit MailboxOperator(CommandMailbox& mailbox) noexcept : mailbox_(mailbox) {}
  OperatorInput read(std::int64_t /*now_ns*/) noexcept override {
    OperatorInput in;
    if (!mailbox_.read(in)) {
      return OperatorInput{};  // nothing published yet: not engaged
    }
    return in;
  }

 private:
  CommandMailbox& mailbox_;
};

}  // namespace orbit::fw
