// Decodes every message on the bus the way lcm-spy does (its LCMTypeDatabase scans the class
// path for LCM types; each message's class is found by its fingerprint) and prints, per channel,
// the type it decoded to. Usage: java SpyDecodeCheck LCM_URL SECONDS
import java.io.ByteArrayInputStream;
import java.io.DataInput;
import java.io.DataInputStream;
import java.util.Map;
import java.util.TreeMap;
import lcm.lcm.LCM;
import lcm.lcm.LCMDataInputStream;
import lcm.lcm.LCMSubscriber;
import lcm.spy.LCMTypeDatabase;

public class SpyDecodeCheck implements LCMSubscriber {
  private final LCMTypeDatabase types = new LCMTypeDatabase();
  private final Map<String, String> seen = new TreeMap<>();

  public synchronized void messageReceived(LCM lcm, String channel, LCMDataInputStream ins) {
    if (channel.startsWith("LCM_SELF_TEST")) return;  // LCM's own loopback probe
    try {
      byte[] data = new byte[ins.available()];
      ins.readFully(data);
      long fingerprint = new DataInputStream(new ByteArrayInputStream(data)).readLong();
      Class<?> cls = types.getClassByFingerprint(fingerprint);
      if (cls == null) {
        seen.put(channel, "UNKNOWN fingerprint " + Long.toHexString(fingerprint));
        return;
      }
      Object message = cls.getConstructor(DataInput.class)
                           .newInstance(new DataInputStream(new ByteArrayInputStream(data)));
      String detail = "";
      if (message instanceof uvd.goal_t) {
        uvd.goal_t g = (uvd.goal_t) message;
        detail = " task_id=" + g.task_id + " num_goals=" + g.num_goals;
      } else if (message instanceof uvd.subgoals_t) {
        detail = " episode=" + ((uvd.subgoals_t) message).episode;
      } else if (message instanceof uvd.status_t) {
        detail = " dim=" + ((uvd.status_t) message).dim;
      }
      seen.put(channel, cls.getName() + detail);
    } catch (Exception e) {
      seen.put(channel, "ERROR " + e);
    }
  }

  public static void main(String[] args) throws Exception {
    SpyDecodeCheck check = new SpyDecodeCheck();
    LCM lcm = new LCM(args[0]);
    lcm.subscribeAll(check);
    Thread.sleep((long) (Double.parseDouble(args[1]) * 1000));
    synchronized (check) {
      for (Map.Entry<String, String> e : check.seen.entrySet())
        System.out.println(e.getKey() + " " + e.getValue());
    }
    System.exit(0);
  }
}
