# Two probes and the standard services (tests/fpp/sample_components.py).
topology: Probes
instances:
  cmdDisp:     {class: fprimepy.components.svc.CommandDispatcher, base_id: 0x0100, queue_size: 8}
  eventLogger: {class: fprimepy.components.svc.EventLogger,       base_id: 0x0200}
  tlmStore:    {class: fprimepy.components.svc.TelemetryStore,    base_id: 0x0300}
  prmDb:       {class: fprimepy.components.svc.PrmDb,             base_id: 0x0400}
  timeSource:  {class: fprimepy.components.svc.TimeSource,        base_id: 0x0500}
  probe1:      {class: tests.fpp.sample_components.Probe, base_id: 0x1000, queue_size: 4, priority: 3}
  probe2:      {class: tests.fpp.sample_components.Probe, base_id: 0x2000}
connections:
  - probe1.readingOut[1] -> probe2.readingIn[1]
  - probe1.blobOut -> probe2.blobIn
patterns:
  command: cmdDisp
  event: eventLogger
  telemetry: tlmStore
  param: prmDb
  time: timeSource
