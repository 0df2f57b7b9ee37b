"""Where tasks run: on Ray (:class:`RayEngine`: a local instance on this machine's cores, or an existing cluster)
or in this process one after the other (:class:`SequentialEngine`, when Ray is not installed or not wanted). Both
take the same task functions and arguments and give the same outcomes; the catalogue and the experiments' piles
use either the same way::

    engine = RayEngine(num_cpus=2)        # or RayEngine(address="ray://head:10001"), SequentialEngine()
    handle = engine.submit(function, *args)
    for handle in engine.wait([handle]):  # the finished ones (the sequential engine runs one here)
        outcome = engine.result(handle)   # EngineError when the engine lost the task (a worker died)
    engine.close()

Ray is the optional extra ``pip install "bestpick[cluster]"`` (a pinned version: the driver and every worker of a
cluster need the same one, and the same bestpick)."""

import concurrent.futures
import itertools
import logging
import re
import socket

import bestpick

#: The extra that brings Ray, and the one line that says how to install it.
INSTALL_HINT = 'pip install "bestpick[cluster]"'
#: How long the check of a cluster's address waits for its head to answer (seconds).
CONNECT_TIMEOUT = 5.0

_ADDRESS = re.compile(r"^(ray://)?(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9]([A-Za-z0-9.-]*[A-Za-z0-9])?):([0-9]{1,5})$")


class EngineError(Exception):
    """The engine lost a task (its worker died, the cluster went away): not a result, the task is tried again by
    the next run."""


def import_ray():
    """The ray module, or ImportError naming the extra to install."""
    try:
        import ray
    except ImportError as e:
        raise ImportError(f"Ray is not installed: {INSTALL_HINT}") from e
    return ray


def have_ray():
    try:
        import_ray()
    except ImportError:
        return False
    return True


def check_address(address, timeout=CONNECT_TIMEOUT):
    """Refuses, in seconds rather than Ray's minutes of retries, a cluster address that is malformed or where
    nothing answers: InputError naming `address`. `address`: ``auto`` (the cluster this machine is a node of),
    ``ray://HOST:PORT`` (Ray Client, the head's port 10001 by default) or ``HOST:PORT`` (the head's GCS, 6379, from a
    node of the cluster). ``auto`` is the address Ray would take (RAY_ADDRESS, or the cluster last started on this
    machine), checked the same way: Ray waits a minute and more for a cluster that has gone. Returns (host, port),
    or None when Ray's lookup of ``auto`` fails (ray.init then says why)."""
    given = address
    if address == "auto":
        address = _auto_address()
        if address is None:
            return None  # Ray's lookup failed: ray.init will say why
    match = _ADDRESS.match(str(address))
    port = int(match.group(4)) if match else 0
    if not match or not 1 <= port <= 65535:
        raise bestpick.InputError(
            f"--address {address}: expected ray://HOST:PORT (Ray Client, port 10001 on the "
            "head by default), HOST:PORT (the head's GCS port, from a node of the cluster) or "
            "auto"
        )
    host = match.group(2).strip("[]")
    if given != address:
        address = f"auto (the cluster at {address})"

    def connect():
        with socket.create_connection((host, port), timeout=timeout):
            pass

    pool = concurrent.futures.ThreadPoolExecutor(max_workers=1)
    try:
        pool.submit(connect).result(timeout=timeout + 1.0)  # a name lookup has no timeout of its own
    except concurrent.futures.TimeoutError:
        raise bestpick.InputError(
            f"--address {address}: no answer from {host}:{port} within {timeout:g} s: is the "
            "Ray head running there and the port open?"
        ) from None
    except OSError as e:
        reason = e.strerror or str(e) or type(e).__name__
        raise bestpick.InputError(
            f"--address {address}: cannot reach {host}:{port} ({reason}): is the Ray head "
            "running there (ray start --head) and the port open?"
        ) from None
    finally:
        pool.shutdown(wait=False)
    return host, port


def _auto_address():
    """The cluster ``--address auto`` means: RAY_ADDRESS, else the one last started on this machine (``ray start``
    records it); InputError when there is none."""
    import_ray()
    try:
        from ray._private.services import canonicalize_bootstrap_address

        found = canonicalize_bootstrap_address("auto")
    except ConnectionError:
        found = None
    except Exception:  # noqa: BLE001 - Ray's own lookup (private to Ray): when it fails, let ray.init say why
        return None
    if found is None:
        raise bestpick.InputError(
            "--address auto: no Ray cluster on this machine (start one with ray start --head, or give ray://HEAD:10001)"
        )
    return found


class SequentialEngine:
    """Runs every task in this process, one after the other, when it is waited for (the core's threads as set:
    --threads, or all cores)."""

    kind = "sequential"
    task_threads = 0  # leave the core's thread count as it is

    def __init__(self):
        self._serial = itertools.count()
        self._queue = {}
        self._done = {}

    def start(self):
        return self

    def describe(self):
        return f"in this process, one task after the other ({bestpick.get_num_threads()} threads)"

    def capacity(self):
        return 1

    def put(self, value):
        return value

    def submit(self, function, *args):
        handle = next(self._serial)
        self._queue[handle] = (function, args)
        return handle

    def wait(self, handles, timeout=None):
        """Runs the first of `handles` still to run and returns it (with any already run)."""
        ready = [h for h in handles if h in self._done]
        if ready:
            return ready
        for handle in handles:
            if handle in self._queue:
                function, args = self._queue.pop(handle)
                self._done[handle] = function(*args)
                return [handle]
        return []

    def result(self, handle):
        return self._done.pop(handle)

    def cancel(self, handles):
        for handle in handles:
            self._queue.pop(handle, None)

    def close(self):
        self._queue.clear()
        self._done.clear()


class RayEngine:
    """Runs tasks on Ray, one CPU each (the core then uses one thread per task): without `address` on a local
    instance started here with `num_cpus` CPUs (default: all cores), with one on the cluster there (see
    :func:`check_address`). Started on first use (:meth:`start`); when Ray is already initialised in this process
    (a test's instance, a user's), that one is used and left running by :meth:`close`."""

    kind = "ray"
    task_threads = 1

    def __init__(self, address=None, num_cpus=None):
        if num_cpus is not None and (isinstance(num_cpus, bool) or not isinstance(num_cpus, int) or num_cpus < 1):
            raise bestpick.InputError(f"--cpus: expected an integer >= 1, got {num_cpus!r}")
        if address is not None and num_cpus is not None:
            raise bestpick.InputError(
                "--cpus is for a local Ray instance; a cluster has the CPUs it has (give --address or --cpus, not both)"
            )
        self.address = address
        self.num_cpus = num_cpus
        self._ray = None
        self._owned = False
        self._remotes = {}

    def start(self):
        if self._ray is not None:
            return self
        ray = import_ray()
        if ray.is_initialized():
            self._ray, self._owned = ray, False
            return self
        if self.address is not None:
            check_address(self.address)
        try:
            if self.address is None:
                # "local": a new instance even when RAY_ADDRESS names a cluster (--address is the way to join one).
                ray.init(
                    address="local",
                    num_cpus=self.num_cpus,
                    include_dashboard=False,
                    log_to_driver=False,
                    logging_level=logging.ERROR,
                )
            elif self.address.startswith("ray://"):
                ray.init(address=self.address, logging_level=logging.ERROR)
            else:
                ray.init(address=self.address, log_to_driver=False, logging_level=logging.ERROR)
        except (ConnectionError, TimeoutError, RuntimeError, ValueError) as e:
            where = f"--address {self.address}" if self.address else "a local Ray instance"
            raise bestpick.InputError(f"{where}: Ray did not connect: {' '.join(str(e).split())}") from None
        self._ray, self._owned = ray, True
        return self

    def describe(self):
        ray = self.start()._ray
        cpus = self.capacity()
        nodes = (
            len([n for n in ray.nodes() if n.get("Alive")])
            if not self.address or not self.address.startswith("ray://")
            else None
        )
        where = "a local Ray instance" if self.address is None else f"the Ray cluster at {self.address}"
        if not self._owned:
            where = "the Ray instance of this process"
        on = f" on {nodes} node{'s' if nodes != 1 else ''}" if nodes and nodes > 1 else ""
        return f"{where}, {cpus} CPUs{on} (Ray {ray.__version__}), one task per CPU"

    def capacity(self):
        return max(1, int(self.start()._ray.cluster_resources().get("CPU", 1)))

    def put(self, value):
        return self.start()._ray.put(value)

    def submit(self, function, *args):
        ray = self.start()._ray
        remote = self._remotes.get(function)
        if remote is None:
            remote = self._remotes[function] = ray.remote(num_cpus=1)(function)
        return remote.remote(*args)

    def wait(self, handles, timeout=None):
        if not handles:
            return []
        ready, _ = self._ray.wait(list(handles), num_returns=1, timeout=timeout)
        if ready:  # and every other one that is done by now
            ready, _ = self._ray.wait(list(handles), num_returns=len(handles), timeout=0)
        return ready

    def result(self, handle):
        ray = self._ray
        try:
            return ray.get(handle)
        except ray.exceptions.RayTaskError as e:
            cause = getattr(e, "cause", None) or e
            raise EngineError(f"{type(cause).__name__}: {' '.join(str(cause).split())[:500]}") from None
        except ray.exceptions.RayError as e:  # a worker or node lost, an object lost
            raise EngineError(f"{type(e).__name__}: {' '.join(str(e).split())[:500]}") from None

    def cancel(self, handles):
        for handle in handles:
            try:
                self._ray.cancel(handle)
            except Exception:  # noqa: BLE001 - a task that ended meanwhile
                pass

    def close(self):
        if self._ray is not None and self._owned:
            self._ray.shutdown()
        self._ray, self._owned, self._remotes = None, False, {}


def make_engine(address=None, num_cpus=None, sequential=False):
    """The engine the command line asks for: sequential with `sequential`; Ray on the cluster at `address`; else a
    local Ray instance when Ray is installed, and sequential when it is not. ImportError naming the extra when an
    address is given without Ray."""
    if sequential:
        if address is not None or num_cpus is not None:
            raise bestpick.InputError("--sequential runs in this process: no --address or --cpus with it")
        return SequentialEngine()
    if address is not None:
        import_ray()
        return RayEngine(address=address)
    if not have_ray():
        if num_cpus is not None:
            import_ray()
        return SequentialEngine()
    return RayEngine(num_cpus=num_cpus)
