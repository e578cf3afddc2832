"""The mypy plugin that makes the component language type-checkable.

``String[40]`` is F Prime's ``string size 40``; at run time it is ``Annotated[str, MaxLen(40),
...]`` (:mod:`fprimepy.core.types`), but a size is not a type to a type checker. This plugin
reads ``String[N]`` as ``str`` and checks that ``N`` is one positive integer. Enable it in the
project's mypy configuration::

    [tool.mypy]
    plugins = ["fprimepy.mypy_plugin"]

The integer types (``U8`` ... ``I64``) and ``F32``/``F64`` need nothing: they are ``int`` and
``float`` to mypy already.
"""

from __future__ import annotations

from collections.abc import Callable

from mypy.plugin import AnalyzeTypeContext, Plugin
from mypy.types import AnyType, RawExpressionType, Type, TypeOfAny

__all__ = ("STRING", "ComponentLanguage", "plugin", "string_of_size")

STRING = "fprimepy.core.types.String"


def string_of_size(ctx: AnalyzeTypeContext) -> Type:
    """``String[N]`` is ``str``; anything else than one positive integer ``N`` is an error."""
    args = ctx.type.args
    size = args[0] if len(args) == 1 else None
    if not (
        isinstance(size, RawExpressionType)
        and isinstance(size.literal_value, int)
        and not isinstance(size.literal_value, bool)
        and size.literal_value > 0
    ):
        ctx.api.fail("String takes one positive size, as in String[40]", ctx.context)
        return AnyType(TypeOfAny.from_error)
    return ctx.api.named_type("builtins.str", [])


class ComponentLanguage(Plugin):
    """Hooks ``String[N]``; everything else is left to mypy."""

    def get_type_analyze_hook(self, fullname: str) -> Callable[[AnalyzeTypeContext], Type] | None:
        return string_of_size if fullname == STRING else None


def plugin(version: str) -> type[Plugin]:
    """mypy's entry point: the plugin class, for every mypy version this project supports."""
    return ComponentLanguage
