# The reference deployment: F Prime's standard services plus three demo components.
# Run it with `fprimepy run topologies/ref.yaml --duration 3`.
topology: Ref
instances:
  cmdDisp:     {class: fprimepy.components.svc.CommandDispatcher, base_id: 0x0100, queue_size: 64, priority: 10}
  eventLogger: {class: fprimepy.components.svc.EventLogger,       base_id: 0x0200, queue_size: 256}
  tlmStore:    {class: fprimepy.components.svc.TelemetryStore,    base_id: 0x0300}
  prmDb:       {class: fprimepy.components.svc.PrmDb,             base_id: 0x0400, queue_size: 32, init: {path: ref-params.dat}}
  timeSource:  {class: fprimepy.components.svc.TimeSource,        base_id: 0x0500}
  rateDriver:  {class: fprimepy.components.svc.RateGroupDriver,   base_id: 0x0600, init: {period: 0.1, dividers: [1, 10]}}
  rateGroup1:  {class: fprimepy.components.svc.RateGroup,         base_id: 0x0700}
  rateGroup2:  {class: fprimepy.components.svc.RateGroup,         base_id: 0x0800}
  signalGen:   {class: fprimepy.components.demo.SignalGen,        base_id: 0x1000, queue_size: 32, init: {sample_rate: 10.0}}
  recorder:    {class: fprimepy.components.demo.Recorder,         base_id: 0x1100, queue_size: 64}
  counter:     {class: fprimepy.components.demo.Counter,          base_id: 0x1200, init: {milestone: 1}}
connections:
  - rateDriver.cycleOut[0] -> rateGroup1.CycleIn       # 10 Hz
  - rateDriver.cycleOut[1] -> rateGroup2.CycleIn       # 1 Hz
  - rateGroup1.RateGroupMemberOut[0] -> signalGen.schedIn
  - rateGroup1.RateGroupMemberOut[1] -> recorder.schedIn
  - rateGroup2.RateGroupMemberOut[0] -> counter.schedIn
  - rateGroup2.RateGroupMemberOut[1] -> tlmStore.Run
  - signalGen.valueOut -> recorder.valueIn
patterns:
  command: cmdDisp
  event: eventLogger
  telemetry: tlmStore
  param: prmDb
  time: timeSource
