// Subscribes with LCM Java to one channel, decodes vsgrasp.tracked_pose_t
// with the generated class from vsgrasp_lcmtypes.jar, prints its fields and
// exits: proves the jar decodes what C++ publishes.
import java.io.IOException;
import lcm.lcm.LCM;
import lcm.lcm.LCMDataInputStream;
import lcm.lcm.LCMSubscriber;

public class DecodeCheck implements LCMSubscriber {
    private volatile boolean done = false;

    public void messageReceived(LCM lcm, String channel, LCMDataInputStream ins) {
        try {
            vsgrasp.tracked_pose_t m = new vsgrasp.tracked_pose_t(ins);
            StringBuilder sb = new StringBuilder();
            sb.append("decoded ").append(channel)
              .append(" source_utime=").append(m.source_utime)
              .append(" status=").append(m.status)
              .append(" detector=").append(m.detector)
              .append(" z=").append(m.pose.translation[2])
              .append(" nmarkers=").append(m.nmarkers)
              .append(" u3=").append(m.markers[3].u);
            System.out.println(sb.toString());
            System.out.flush();
            done = true;
        } catch (IOException e) {
            System.out.println("decode failed: " + e);
            System.exit(3);
        }
    }

    public static void main(String[] args) throws Exception {
        LCM lcm = new LCM(args[0]);
        DecodeCheck c = new DecodeCheck();
        lcm.subscribe(args[1], c);
        System.out.println("ready");
        System.out.flush();
        long end = System.currentTimeMillis() + 30000;
        while (!c.done && System.currentTimeMillis() < end) Thread.sleep(10);
        lcm.close();
        System.exit(c.done ? 0 : 4);
    }
}
