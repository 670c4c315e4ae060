# SPDX-License-Identifier: MIT
# Host tools: chat-train lands with the chat-train issues (#6, #7); install-deps is a script.
