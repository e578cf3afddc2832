# A component whose event format fpp-check rejects (tests/fpp/sample_components.py).
topology: Gauges
instances:
  cmdDisp:     {class: fprimepy.components.svc.CommandDispatcher, base_id: 0x0100}
  eventLogger: {class: fprimepy.components.svc.EventLogger, base_id: 0x0200}
  tlmStore:    {class: fprimepy.components.svc.TelemetryStore, base_id: 0x0300}
  gauge:       {class: tests.fpp.sample_components.Gauge, base_id: 0x1000}
patterns:
  command: cmdDisp
  event: eventLogger
  telemetry: tlmStore
