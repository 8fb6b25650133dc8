"""The STEP writer of `assembly.step`: build123d's `export_step` (the same XDE document, header
and settings), with the assembly occurrences numbered from 1 in the model before it is
written.

OCCT names each NEXT_ASSEMBLY_USAGE_OCCURRENCE with a counter that lives as long as the
process, so the second and later exports in one process (a batch build's worker) named them
'5'.., '9'..: renaming them in the written text kept the lines wrapped for the longer names,
and from '10' on the file differed from a fresh process's. Renamed in the model, the writer
wraps them as it does the first time. The names are labels only: entities refer to each
other by #id.
"""

from __future__ import annotations

from pathlib import Path

from build123d import Compound
from build123d.build_enums import PrecisionMode, Unit
from build123d.exporters3d import _create_xde
from OCP.APIHeaderSection import APIHeaderSection_MakeHeader
from OCP.IFSelect import IFSelect_ReturnStatus
from OCP.IGESControl import IGESControl_Controller
from OCP.Interface import Interface_Static
from OCP.Message import Message, Message_Gravity
from OCP.STEPCAFControl import STEPCAFControl_Controller, STEPCAFControl_Writer
from OCP.STEPControl import STEPControl_Controller, STEPControl_StepModelType
from OCP.StepRepr import StepRepr_NextAssemblyUsageOccurrence
from OCP.TCollection import TCollection_HAsciiString
from OCP.XSControl import XSControl_WorkSession

ORIGINATING_SYSTEM = "build123d"
"""The header's originating system, as build123d's `export_step` writes it."""


def export_assembly_step(assembly: Compound, path: Path, timestamp: str) -> None:
    """Write `assembly` (mm) to `path` as build123d's `export_step(assembly, path,
    timestamp=timestamp)` does (pcurves written, average precision), its assembly occurrences
    named '1', '2', .. in file order. Raises RuntimeError if OCCT cannot write the file."""
    doc = _create_xde(assembly, Unit.MM, auto_naming=True)
    for printer in Message.DefaultMessenger_s().Printers():  # no OCCT chatter on the console
        printer.SetTraceLevel(Message_Gravity.Message_Fail)
    writer = STEPCAFControl_Writer(XSControl_WorkSession(), False)
    writer.SetColorMode(True)
    writer.SetLayerMode(True)
    writer.SetNameMode(True)
    header = APIHeaderSection_MakeHeader(writer.Writer().Model())
    if not header.IsDone():  # an empty, consistent header (OCCT 7.9)
        header = APIHeaderSection_MakeHeader(0)
        header.Apply(writer.Writer().Model())
    if assembly.label:
        header.SetName(TCollection_HAsciiString(assembly.label))
    header.SetTimeStamp(TCollection_HAsciiString(timestamp))
    header.SetOriginatingSystem(TCollection_HAsciiString(ORIGINATING_SYSTEM))
    STEPCAFControl_Controller.Init_s()
    STEPControl_Controller.Init_s()
    IGESControl_Controller.Init_s()
    Interface_Static.SetIVal_s("write.surfacecurve.mode", 1)
    Interface_Static.SetIVal_s("write.precision.mode", PrecisionMode.AVERAGE.value)
    writer.Transfer(doc, STEPControl_StepModelType.STEPControl_AsIs)
    renumber_occurrences(writer.Writer().Model())
    if writer.Write(str(path)) != IFSelect_ReturnStatus.IFSelect_RetDone:
        raise RuntimeError(f"OCCT could not write {path}")


def renumber_occurrences(model) -> int:
    """Name the model's NEXT_ASSEMBLY_USAGE_OCCURRENCE entities '1', '2', .. in model (= file)
    order; returns how many there are."""
    n = 0
    for i in range(1, model.NbEntities() + 1):
        entity = model.Value(i)
        if isinstance(entity, StepRepr_NextAssemblyUsageOccurrence):
            n += 1
            entity.SetId(TCollection_HAsciiString(str(n)))
    return n
