# Copyright 2026 dmp_glde_ros developers
# All rights reserved.
#
# Permission is hereby granted, free of charge, to any person obtaining a copy
# of this software and associated documentation files (the "Software"), to deal
# in the Software without restriction, including without limitation the rights
# to use, copy, modify, merge, publish, distribute, sublicense, and/or sell
# copies of the Software, and to permit persons to whom the Software is
# furnished to do so, subject to the following conditions:
#
# The above copyright notice and this permission notice shall be included in
# all copies or substantial portions of the Software.
#
# THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR
# IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY,
# FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL
# THE AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER
# LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM,
# OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN
# THE SOFTWARE.


"""Lazy public names for the core's packages, so that importing a package stays cheap."""
import importlib
from typing import Callable, Dict, List, Tuple

__all__ = ['lazy_exports']


def lazy_exports(package: str, homes: Dict[str, str]) -> Tuple[List[str], Callable]:
    """
    Return ``__all__`` and a module ``__getattr__`` that imports each name on first use.

    Parameters
    ----------
    package
        ``__name__`` of the package whose API this is
    homes
        public name -> the module that defines it

    Returns
    -------
    tuple
        (sorted list of the names, the PEP 562 ``__getattr__``)

    """
    def __getattr__(name):
        module = homes.get(name)
        if module is None:
            raise AttributeError(f'module {package!r} has no attribute {name!r}')
        return getattr(importlib.import_module(module), name)

    return sorted(homes), __getattr__
