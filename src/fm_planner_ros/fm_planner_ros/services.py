"""One way to call a ROS 2 service from tools and tests: wait for it, call, resend if lost.

Why resend: a server can answer before its response writer has discovered the client's
response reader (discovery is matched separately on each side). Fast DDS then waits a
moment, logs ``failed to send response (timeout)`` and drops the answer, so the client
waits for nothing. ``wait_for_service`` cannot see this: it reports what the *client*
has matched. It happens on the first call after discovery and more often on a loaded
machine. For an idempotent service (parameters, reset, list) the cure is to send the
request again; a non-idempotent one is sent once and reported as lost.
"""

from __future__ import annotations

import time


class ServiceError(RuntimeError):
    """The service was not available, or no answer came within the deadline."""


def call_service(executor, client, request, timeout: float, *,
                 resend_after: float | None = None, what: str | None = None):
    """Call ``client`` with ``request`` and return the response.

    Args:
        executor: an executor spinning the client's node (spun here, on this thread).
        client: an rclpy client.
        request: the request message.
        timeout: the whole deadline, discovery included [s].
        resend_after: for idempotent services only: send again when no answer came this
            long after a send [s]; None sends once.
        what: the name in error messages (default: the service name).

    Raises:
        ServiceError: not available, or no answer within ``timeout``.
    """
    name = what or client.srv_name
    deadline = time.monotonic() + float(timeout)
    if not client.wait_for_service(timeout_sec=max(0.0, deadline - time.monotonic())):
        raise ServiceError(f'service {name} not available within {timeout:.0f} s')
    sends = 0
    while True:
        fut = client.call_async(request)
        sends += 1
        left = deadline - time.monotonic()
        wait = left if resend_after is None else min(left, float(resend_after))
        executor.spin_until_future_complete(fut, timeout_sec=max(0.0, wait))
        if fut.done():
            return fut.result()
        # Forget the lost request: a late answer to it must not be taken for the next one.
        client.remove_pending_request(fut)
        if resend_after is None or time.monotonic() >= deadline:
            raise ServiceError(f'service {name} did not answer within {timeout:.0f} s '
                               f'({sends} send{"s" if sends > 1 else ""})')
