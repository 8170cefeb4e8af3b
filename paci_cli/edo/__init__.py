"""The Comau e.DO link: rosbridge v2 messages, transports, the acknowledged client, init.

Modules: :mod:`protocol` (codes and message builders, FACTS §4–5), :mod:`transport`
(roslibpy, dry run, frame record), :mod:`client` (state, joint feedback and the ack
accounting), :mod:`heartbeat`, :mod:`init` (the calibration state machine), :mod:`stream`
(``paci send-edo``'s streaming loop) and :mod:`emulator` (a rosbridge e.DO on 127.0.0.1, with
:mod:`motion` and :mod:`schema`).
"""
