"""``framework.fpp``: the F Prime definitions an export refers to, so that it stands alone.

fprimepy's components use ``Fw`` ports, enums and types and ``Svc.Sched``; ``fpp-to-dict`` also
needs about fifteen configuration symbols (fprime ``default/config/FpConfig.fpp``) and the GDS reads
``ComCfg`` and ``TimeBase`` from the dictionary. The values are F Prime's defaults. In a real F Prime
build, drop this file: ``Fw``, ``Svc`` and ``default/config`` define all of it.
"""

from __future__ import annotations

__all__ = ("FRAMEWORK_FPP",)

FRAMEWORK_FPP = """\
# F Prime framework stubs for checking this export on its own (fpp-check, fpp-to-dict).
# Drop this file when building inside F Prime: Fw, Svc and default/config define these.

# ----- configuration (default/config/FpConfig.fpp, ComCfg.fpp)
constant FW_FIXED_LENGTH_STRING_SIZE = 256
type FwSizeStoreType = U16
type FwSizeType = U64
type FwOpcodeType = U32
type FwEventIdType = U32
type FwChanIdType = U32
type FwPrmIdType = U32
type FwPacketDescriptorType = U16
type FwTimeBaseStoreType = U16
type FwTimeContextStoreType = U8
type FwTlmPacketizeIdType = U16
type FwDpIdType = U32
type FwDpPriorityType = U32

dictionary enum TimeBase: FwTimeBaseStoreType {
  TB_NONE = 0
  TB_PROC_TIME = 1
  TB_WORKSTATION_TIME = 2
  TB_DONT_CARE = 0xFFFF
} default TB_NONE

module ComCfg {
  dictionary constant SpacecraftId = 0x44
  dictionary constant TmFrameFixedSize = 1024
  dictionary enum Apid: FwPacketDescriptorType {
    FW_PACKET_COMMAND = 0x0000
    FW_PACKET_TELEM = 0x0001
    FW_PACKET_LOG = 0x0002
    FW_PACKET_FILE = 0x0003
    FW_PACKET_PACKETIZED_TLM = 0x0004
    FW_PACKET_DP = 0x0005
    FW_PACKET_IDLE = 0x0006
    FW_PACKET_PARAM = 0x0007
    FW_PACKET_HAND = 0x00FE
    FW_PACKET_UNKNOWN = 0x00FF
    SPP_IDLE_PACKET = 0x07FF
  } default FW_PACKET_UNKNOWN
}

module Fw {
  # ----- types the framework ports carry (C++ classes in F Prime)
  type CmdArgBuffer
  type LogBuffer
  type TlmBuffer
  type ParamBuffer
  type TextLogString
  type Time

  # ----- enums (Fw/Cmd/Cmd.fpp, Fw/Log/Log.fpp, Fw/Prm/Prm.fpp)
  enum CmdResponse {
    OK = 0
    INVALID_OPCODE = 1
    VALIDATION_ERROR = 2
    FORMAT_ERROR = 3
    EXECUTION_ERROR = 4
    BUSY = 5
  }
  enum LogSeverity {
    FATAL = 1
    WARNING_HI = 2
    WARNING_LO = 3
    COMMAND = 4
    ACTIVITY_HI = 5
    ACTIVITY_LO = 6
    DIAGNOSTIC = 7
  }
  enum ParamValid {
    UNINIT = 0
    VALID = 1
    INVALID = 2
    DEFAULT = 3
  }

  # ----- the special ports' types
  port Cmd(opCode: FwOpcodeType, cmdSeq: U32, ref args: CmdArgBuffer)
  port CmdReg(opCode: FwOpcodeType)
  port CmdResponse(opCode: FwOpcodeType, cmdSeq: U32, response: CmdResponse)
  port Log($id: FwEventIdType, ref timeTag: Fw.Time, $severity: LogSeverity, ref args: LogBuffer)
  port LogText(
    $id: FwEventIdType
    ref timeTag: Fw.Time
    $severity: LogSeverity
    ref $text: TextLogString
  )
  port Tlm($id: FwChanIdType, ref timeTag: Fw.Time, ref val: TlmBuffer)
  port Time(ref $time: Fw.Time)
  port PrmGet($id: FwPrmIdType, ref val: ParamBuffer) -> ParamValid
  port PrmSet($id: FwPrmIdType, ref val: ParamBuffer)

  # ----- data products: implied uses of fpp-to-dict
  enum DpState { UNTRANSMITTED, PARTIAL, TRANSMITTED }
  module DpCfg {
    constant CONTAINER_USER_DATA_SIZE = 32
    enum ProcType { NONE }
  }
}

module Svc {
  @ A rate-group tick (Svc/Sched/Sched.fpp)
  port Sched(context: U32)
}
"""
